#include "render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstring>

namespace ftlab {

struct OffscreenRenderer::Impl {
  MjModelPtr model;  // private copy: its offsamples setting is ours
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's window buffer, RGBA rows bottom-up
  bool window = false;                   // drawing into gl_buffer (no MSAA), not offscreen
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  std::vector<unsigned char> rgb, flipped;
};

void CheckRenderSize(const mjModel* m, int width, int height, bool video) {
  if (width < 16 || height < 16 || width > m->vis.global.offwidth ||
      height > m->vis.global.offheight) {
    throw RenderError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is outside 16x16.." + std::to_string(m->vis.global.offwidth) + "x" +
                      std::to_string(m->vis.global.offheight) +
                      " (the model's <visual><global offwidth offheight>)");
  }
  if (video && (width % 2 != 0 || height % 2 != 0)) {
    throw RenderError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                      ": a video needs an even width and height (H.264 in yuv420p)");
  }
}

void CheckRenderSpec(const mjModel* m, const RenderSpec& spec, bool video) {
  CheckRenderSize(m, spec.width, spec.height, video);
  if (!spec.camera.name.empty() && mj_name2id(m, mjOBJ_CAMERA, spec.camera.name.c_str()) < 0) {
    std::string names;
    for (int i = 0; i < m->ncam; ++i) {
      const char* n = mj_id2name(m, mjOBJ_CAMERA, i);
      if (n) names += (names.empty() ? "'" : ", '") + std::string(n) + "'";
    }
    throw RenderError("camera '" + spec.camera.name + "' not found in the model (it has " +
                      (names.empty() ? std::string("none") : names) + ")");
  }
}

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height, bool multisample,
                                     bool shadows, bool reflections, bool smooth_textures)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height), shadows_(shadows),
      reflections_(reflections) {
  CheckRenderSize(m, width, height, false);
  Impl& im = *impl_;
  im.model.reset(mj_copyModel(nullptr, m));
  im.model->vis.quality.offsamples = multisample ? 4 : 0;
  im.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!im.ctx) throw RenderError("OSMesa context creation failed");
  im.gl_buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(im.ctx, im.gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(im.ctx);
    throw RenderError("OSMesaMakeCurrent failed");
  }
  mjv_defaultScene(&im.scn);
  mjv_defaultCamera(&im.cam);
  mjv_defaultOption(&im.opt);
  mjr_defaultContext(&im.con);
  mjv_makeScene(im.model.get(), &im.scn, 2000);
  mjr_makeContext(im.model.get(), &im.con, mjFONTSCALE_100);
  if (!smooth_textures) {
    for (int i = 0; i < im.con.ntexture; ++i) {
      if (im.con.textureType[i] != mjTEXTURE_2D) continue;
      glBindTexture(GL_TEXTURE_2D, im.con.texture[i]);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  // Without MSAA, OSMesa's own buffer (the "window") is the image: no framebuffer read-back.
  im.window = !multisample && im.con.windowAvailable;
  mjr_setBuffer(im.window ? mjFB_WINDOW : mjFB_OFFSCREEN, &im.con);
  if (im.con.currentBuffer != (im.window ? mjFB_WINDOW : mjFB_OFFSCREEN)) {
    throw RenderError("cannot select the OSMesa render buffer");
  }
  im.rgb.resize(static_cast<size_t>(width) * height * 3);
  im.flipped.resize(im.rgb.size());
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& im = *impl_;
  // mjr_freeContext deletes GL objects of the current context: make it ours.
  if (im.ctx && OSMesaGetCurrentContext() != im.ctx) {
    OSMesaMakeCurrent(im.ctx, im.gl_buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  }
  mjr_freeContext(&im.con);
  mjv_freeScene(&im.scn);
  if (im.ctx) OSMesaDestroyContext(im.ctx);
}

namespace {

void AddArrow(mjvScene* scn, const Vec3& from, const Vec3& vec, const float rgba[4], double width) {
  if (scn->ngeom >= scn->maxgeom || vec.norm() < 1e-6) return;
  mjvGeom* g = scn->geoms + scn->ngeom++;
  const mjtNum size[3] = {width, width, vec.norm()};
  mjv_initGeom(g, mjGEOM_ARROW, size, nullptr, nullptr, rgba);
  const Vec3 to = from + vec;
  mjv_makeConnector(g, mjGEOM_ARROW, width, from.x(), from.y(), from.z(), to.x(), to.y(), to.z());
}

}  // namespace

const std::vector<unsigned char>& OffscreenRenderer::Render(const mjData* d, const CameraSpec& c,
                                                            const Overlay& ov, int tcp_site) {
  Impl& im = *impl_;
  const mjModel* m = im.model.get();
  if (OSMesaGetCurrentContext() != im.ctx) {  // another renderer of this thread drew last
    if (!OSMesaMakeCurrent(im.ctx, im.gl_buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw RenderError("OSMesaMakeCurrent failed");
    }
    mjr_setBuffer(im.window ? mjFB_WINDOW : mjFB_OFFSCREEN, &im.con);
  }
  if (!c.name.empty()) {
    const int id = mj_name2id(m, mjOBJ_CAMERA, c.name.c_str());
    if (id < 0) throw RenderError("camera '" + c.name + "' not found in the model");
    im.cam.type = mjCAMERA_FIXED;
    im.cam.fixedcamid = id;
  } else {
    im.cam.type = mjCAMERA_FREE;
    const Vec3 look = c.track_tool ? Vec3(d->site_xpos + 3 * tcp_site) : c.lookat;
    for (int i = 0; i < 3; ++i) im.cam.lookat[i] = look[i];
    im.cam.distance = c.distance;
    im.cam.azimuth = c.azimuth;
    im.cam.elevation = c.elevation;
  }
  mjv_updateScene(m, const_cast<mjData*>(d), &im.opt, nullptr, &im.cam, mjCAT_ALL, &im.scn);
  im.scn.flags[mjRND_SHADOW] = shadows_;
  im.scn.flags[mjRND_REFLECTION] = reflections_;
  if (ov.has_force) {
    const Vec3 p(d->site_xpos + 3 * tcp_site);
    const float red[4] = {0.95f, 0.55f, 0.0f, 1}, green[4] = {0.1f, 0.9f, 0.2f, 0.35f};
    const float blue[4] = {0.1f, 0.3f, 0.95f, 1}, cyan[4] = {0.2f, 0.8f, 0.9f, 0.6f};
    // Force arrows end at the TCP (the push on the surface stays visible outside it) and are wider
    // than the tool, which they often run along: commanded translucent green, measured orange.
    AddArrow(&im.scn, p - ov.F_commanded * ov.force_scale, ov.F_commanded * ov.force_scale, green, 0.03);
    AddArrow(&im.scn, p - ov.F_measured * ov.force_scale, ov.F_measured * ov.force_scale, red, 0.023);
    AddArrow(&im.scn, p, ov.T_commanded * ov.torque_scale, cyan, 0.006);
    AddArrow(&im.scn, p, ov.T_measured * ov.torque_scale, blue, 0.004);
  }
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &im.scn, &im.con);
  if (!ov.hud_left.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, ov.hud_left.c_str(), nullptr, &im.con);
  }
  if (!ov.hud_right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, ov.hud_right.c_str(), nullptr, &im.con);
  }
  const size_t row = static_cast<size_t>(width_) * 3;
  if (im.window) {
    glFinish();  // llvmpipe's rasterizer threads are done with gl_buffer
    // RGBA rows bottom-up -> RGB rows top-down, in one pass.
    for (int y = 0; y < height_; ++y) {
      const unsigned char* src = im.gl_buffer.data() + static_cast<size_t>(height_ - 1 - y) * width_ * 4;
      unsigned char* dst = im.flipped.data() + y * row;
      for (int x = 0; x < width_; ++x, src += 4, dst += 3) {
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
    }
    return im.flipped;
  }
  mjr_readPixels(im.rgb.data(), nullptr, viewport, &im.con);
  // mjr_readPixels rows are bottom-up.
  for (int y = 0; y < height_; ++y) {
    std::memcpy(im.flipped.data() + y * row, im.rgb.data() + (height_ - 1 - y) * row, row);
  }
  return im.flipped;
}

}  // namespace ftlab
