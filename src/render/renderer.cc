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
    std::string presets;
    for (const char* p : kPresetNames) presets += (presets.empty() ? "" : ", ") + std::string(p);
    throw RenderError("camera '" + spec.camera.name + "' not found in the model (it has " +
                      (names.empty() ? std::string("none") : names) + "; presets: " + presets +
                      ")");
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

// The rotation taking z to the unit vector `dir` (row-major, as mjvGeom::mat).
Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor> ZTo(const Vec3& dir) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), dir).toRotationMatrix();
}

void AddArrow(mjvScene* scn, const Overlay::Arrow& a) {
  const double length = a.vec.norm();
  if (scn->ngeom >= scn->maxgeom || !(length > 1e-6) || !a.from.allFinite()) return;
  // Placed directly: MuJoCo 2.2's mjv_makeConnector draws an arrow half the way to its end point
  // (measured by Renderer.ArrowAppearsBetweenTheProjectionsOfItsEnds).
  mjvGeom* g = scn->geoms + scn->ngeom++;
  const mjtNum size[3] = {a.width, a.width, 2 * length};  // drawn length: size[2] / 2
  const auto R = ZTo(a.vec / length);
  mjv_initGeom(g, mjGEOM_ARROW, size, a.from.data(), R.data(), a.rgba);
  g->emission = 0.3f;  // the colour reads the same on the shaded side (legend, pixel tests)
}

void AddMarker(mjvScene* scn, const Overlay::Marker& k) {
  if (scn->ngeom >= scn->maxgeom || !k.center.allFinite() || !k.axis.allFinite()) return;
  mjvGeom* g = scn->geoms + scn->ngeom++;
  const auto R = ZTo(k.axis.normalized());  // a cylinder's axis is its local z
  const mjtNum size[3] = {k.radius, 0.5 * k.thickness, 0};  // as a model cylinder: radius, half-height
  mjv_initGeom(g, mjGEOM_CYLINDER, size, k.center.data(), R.data(), k.rgba);
  g->emission = 0.3f;
}

void AddSegment(mjvScene* scn, const Overlay::Segment& k) {
  const Vec3 v = k.to - k.from;
  const double length = v.norm();
  if (scn->ngeom >= scn->maxgeom || !(length > 1e-9) || !k.from.allFinite() || !k.to.allFinite()) {
    return;
  }
  mjvGeom* g = scn->geoms + scn->ngeom++;
  const auto R = ZTo(v / length);  // a line runs along its local z from its position
  const mjtNum size[3] = {k.width_px, k.width_px, length};
  mjv_initGeom(g, mjGEOM_LINE, size, k.from.data(), R.data(), k.rgba);
}

}  // namespace

const std::vector<unsigned char>& OffscreenRenderer::Render(const mjData* d, const ViewSpec& v,
                                                            const Overlay& ov, int tcp_site) {
  Impl& im = *impl_;
  const mjModel* m = im.model.get();
  if (OSMesaGetCurrentContext() != im.ctx) {  // another renderer of this thread drew last
    if (!OSMesaMakeCurrent(im.ctx, im.gl_buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw RenderError("OSMesaMakeCurrent failed");
    }
    mjr_setBuffer(im.window ? mjFB_WINDOW : mjFB_OFFSCREEN, &im.con);
  }
  if (v.fixed_id >= 0) {
    if (v.fixed_id >= m->ncam) throw RenderError("camera id out of range");
    im.cam.type = mjCAMERA_FIXED;
    im.cam.fixedcamid = v.fixed_id;
  } else {
    im.cam.type = mjCAMERA_FREE;
    const Vec3 look = v.free.track_tcp ? Vec3(d->site_xpos + 3 * tcp_site) : v.free.lookat;
    for (int i = 0; i < 3; ++i) im.cam.lookat[i] = look[i];
    im.cam.distance = v.free.distance;
    im.cam.azimuth = v.free.azimuth;
    im.cam.elevation = v.free.elevation;
  }
  mjv_updateScene(m, const_cast<mjData*>(d), &im.opt, nullptr, &im.cam, mjCAT_ALL, &im.scn);
  im.scn.flags[mjRND_SHADOW] = shadows_;
  im.scn.flags[mjRND_REFLECTION] = reflections_;
  for (const Overlay::Marker& k : ov.markers) AddMarker(&im.scn, k);
  for (const Overlay::Segment& k : ov.segments) AddSegment(&im.scn, k);
  for (const Overlay::Arrow& a : ov.arrows) AddArrow(&im.scn, a);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &im.scn, &im.con);
  if (!ov.hud_left.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, ov.hud_left.c_str(), nullptr, &im.con);
  }
  if (!ov.hud_right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, ov.hud_right.c_str(), nullptr, &im.con);
  }
  // The legend: one box per line, in its arrow's colour, stacked up from the bottom left.
  const int line = static_cast<int>(im.con.charHeight) + 6, pad = 8;
  int y = pad + line * static_cast<int>(ov.legend.size());
  for (const Overlay::Label& l : ov.legend) {
    y -= line;
    int w = 0;
    for (const char* c = l.text.c_str(); *c; ++c) {
      const unsigned char u = static_cast<unsigned char>(*c);
      w += im.con.charWidth[u < 127 ? u : '?'];
    }
    w = w * 9 / 8 + 12;  // mjr_label centres the text: room for the glyphs' spacing
    const mjrRect box = {pad, y, w, line - 2};
    const float lum = 0.3f * l.rgb[0] + 0.59f * l.rgb[1] + 0.11f * l.rgb[2];
    const float ink = lum > 0.5f ? 0.0f : 1.0f;  // black on light boxes, white on dark
    mjr_label(box, mjFONT_NORMAL, l.text.c_str(), l.rgb[0], l.rgb[1], l.rgb[2], 0.85f, ink, ink,
              ink, &im.con);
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
