#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/framing.h"
#include "render/overlays.h"
#include "render/renderer.h"
#include "render/replay.h"
#include "render/video.h"
#include "scenario/scenario.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;
using Vec2 = Eigen::Vector2d;

ArmModel Arm() { return ArmModel::Load(test::ShippedArm(false)); }

// mjData of `arm` at joint positions q, after mj_forward.
MjDataPtr Posed(const ArmModel& arm, const Vec6& q) {
  MjDataPtr d = arm.MakeData();
  for (int i = 0; i < 6; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
  mj_forward(arm.model(), d.get());
  return d;
}

// Decodes frame `index` of a video to RGB with ffmpeg.
std::vector<unsigned char> DecodeFrame(const std::string& video, int index, int w, int h) {
  const std::string raw = test::TempDir("decode") + "/f.rgb";
  const std::string cmd = "ffmpeg -v error -y -i '" + video + "' -vf 'select=eq(n\\," +
                          std::to_string(index) + ")' -vframes 1 -f rawvideo -pix_fmt rgb24 '" +
                          raw + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const std::string bytes = test::ReadFile(raw);
  EXPECT_EQ(bytes.size(), static_cast<size_t>(w) * h * 3);
  return std::vector<unsigned char>(bytes.begin(), bytes.end());
}

double MeanAbsDiff(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += std::abs(int(a[i]) - int(b[i]));
  return s / a.size();
}

long FrameCount(const std::string& video) {
  FILE* p = popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                   "stream=nb_read_frames -of csv=p=0 '" + video + "'").c_str(), "r");
  long n = -1;
  if (p && std::fscanf(p, "%ld", &n) != 1) n = -1;
  if (p) pclose(p);
  return n;
}

TEST(Renderer, ToolIsWhereTheCameraLooksAndImagesRepeat) {
  const ArmModel arm = Arm();
  MjDataPtr d = Posed(arm, (Vec6() << 0, -1.57, 1.57, -1.57, -1.57, 0).finished());
  OffscreenRenderer r(arm.model(), 160, 120, false);
  ViewSpec cam;
  cam.free.track_tcp = true;  // look at the TCP: it projects to the image centre
  cam.free.distance = 0.25;
  cam.free.azimuth = 90;  // from the side (-y): the workpiece is not between camera and tool
  cam.free.elevation = -10;
  const std::vector<unsigned char> img = r.Render(d.get(), cam, Overlay{}, arm.tcp_site());
  ASSERT_EQ(img.size(), 160u * 120u * 3u);
  // Not uniform.
  int lo = 255, hi = 0;
  for (unsigned char c : img) lo = std::min<int>(lo, c), hi = std::max<int>(hi, c);
  EXPECT_GT(hi - lo, 100);
  // The tool's material is red (0.85, 0.2, 0.15): the pixels around the centre are red-dominated.
  int red = 0;
  for (int y = 55; y < 65; ++y) {
    for (int x = 75; x < 85; ++x) {
      const unsigned char* p = &img[(y * 160 + x) * 3];
      if (p[0] > 1.8 * p[1] && p[0] > 1.8 * p[2] && p[0] > 60) ++red;
    }
  }
  EXPECT_GT(red, 20) << "centre is not the tool";  // the TCP is the tip's edge: ~1/3 of the patch
  // Same image twice; rows are top-down (the floor, below the horizon, is at the bottom).
  EXPECT_EQ(r.Render(d.get(), cam, Overlay{}, arm.tcp_site()), img);
  EXPECT_THROW(OffscreenRenderer(arm.model(), 5000, 100, false), RenderError);
}

// The direct path (no MSAA: OSMesa's buffer read in place, RGBA bottom-up converted by us) against
// MuJoCo's own read-back (mjr_readPixels of the 4x MSAA offscreen buffer), and nearest against
// trilinear textures: the same picture up to anti-aliased edges - channel order, row order and
// framing included.
TEST(Renderer, DirectBufferMatchesMujocosReadBack) {
  const ArmModel arm = Arm();
  MjDataPtr d = Posed(arm, (Vec6() << 0.3, -1.2, 1.5, -1.8, -1.57, 0).finished());
  ViewSpec cam;
  cam.free.lookat = Vec3(0.3, 0.0, 0.3);
  cam.free.distance = 1.5;
  cam.free.azimuth = 120;
  cam.free.elevation = -25;
  const int w = 320, h = 240;
  OffscreenRenderer direct(arm.model(), w, h, /*multisample=*/false, false, false, /*smooth=*/false);
  OffscreenRenderer msaa(arm.model(), w, h, /*multisample=*/true, false, false, /*smooth=*/true);
  OffscreenRenderer direct_smooth(arm.model(), w, h, false, false, false, true);
  const auto a = direct.Render(d.get(), cam, Overlay{}, arm.tcp_site());
  const auto b = msaa.Render(d.get(), cam, Overlay{}, arm.tcp_site());
  const auto c = direct_smooth.Render(d.get(), cam, Overlay{}, arm.tcp_site());
  EXPECT_LT(MeanAbsDiff(a, b), 3.0);
  EXPECT_LT(MeanAbsDiff(a, c), 2.0);
  // Rows top-down in both: the floor fills the bottom rows, the dark background the top ones.
  auto row_mean = [&](const std::vector<unsigned char>& img, int y) {
    double m = 0;
    for (int x = 0; x < w * 3; ++x) m += img[y * w * 3 + x];
    return m / (w * 3);
  };
  EXPECT_NEAR(row_mean(a, h - 2), row_mean(b, h - 2), 3.0);
  EXPECT_NEAR(row_mean(a, 1), row_mean(b, 1), 3.0);
  // A flipped or channel-swapped image would be far off.
  std::vector<unsigned char> flipped(a.size());
  for (int y = 0; y < h; ++y) std::copy_n(a.begin() + (h - 1 - y) * w * 3, w * 3, flipped.begin() + y * w * 3);
  EXPECT_GT(MeanAbsDiff(flipped, b), 10.0);
}

// Pixels of `img` (w x h) close to colour rgb (0..1) in hue: each channel within tol of the
// colour scaled to the pixel's brightness.
struct Blob {
  int n = 0;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
};
Blob FindColour(const std::vector<unsigned char>& img, int w, int h, const float rgb[3],
                double tol = 0.12) {
  Blob b;
  const double cmax = std::max({rgb[0], rgb[1], rgb[2]});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &img[(static_cast<size_t>(y) * w + x) * 3];
      const double pmax = std::max({p[0], p[1], p[2]}) / 255.0;
      if (pmax < 0.25) continue;
      bool ok = true;
      for (int c = 0; c < 3 && ok; ++c) ok = std::abs(p[c] / 255.0 / pmax - rgb[c] / cmax) < tol;
      if (!ok) continue;
      ++b.n;
      b.x0 = std::min<double>(b.x0, x);
      b.y0 = std::min<double>(b.y0, y);
      b.x1 = std::max<double>(b.x1, x);
      b.y1 = std::max<double>(b.y1, y);
    }
  }
  return b;
}

// An overlay arrow appears where the free camera projects its tail and head (the projection
// written from MuJoCo's camera conventions, checked here against MuJoCo's renderer).
TEST(Renderer, ArrowAppearsBetweenTheProjectionsOfItsEnds) {
  const ArmModel arm = Arm();
  MjDataPtr d = Posed(arm, (Vec6() << 0, -1.57, 1.57, -1.57, -1.57, 0).finished());
  const int w = 320, h = 240;
  OffscreenRenderer r(arm.model(), w, h, false);
  ViewSpec cam;
  cam.free = {Vec3(0.9, -0.4, 0.6), 0.6, 30.0, -25.0, false};  // over empty floor
  Overlay ov;
  const Vec3 tail(0.85, -0.45, 0.55), vec(0.1, 0.05, 0.08);
  ov.arrows.push_back({tail, vec, {1.0f, 0.5f, 0.0f, 1.0f}, 0.006});
  const auto img = r.Render(d.get(), cam, ov, arm.tcp_site());
  const float orange[3] = {1.0f, 0.5f, 0.0f};
  const Blob b = FindColour(img, w, h, orange);
  ASSERT_GT(b.n, 30);
  double xt, yt, xh, yh;
  ASSERT_TRUE(ProjectToImage(cam.free, arm.model()->vis.global.fovy, w, h, tail, &xt, &yt));
  ASSERT_TRUE(ProjectToImage(cam.free, arm.model()->vis.global.fovy, w, h, tail + vec, &xh, &yh));
  EXPECT_NEAR(b.x0, std::min(xt, xh), 6);
  EXPECT_NEAR(b.x1, std::max(xt, xh), 6);
  EXPECT_NEAR(b.y0, std::min(yt, yh), 6);
  EXPECT_NEAR(b.y1, std::max(yt, yh), 6);
}

class VideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (FindProgram("ffmpeg").empty() || FindProgram("ffprobe").empty()) GTEST_SKIP() << "no ffmpeg";
    out_ = test::TempDir("video_run");
    const auto r = test::RunFtlab("run scenarios/hold.yaml --out " + out_ +
                                  " --video --set duration=0.4 --set loads=[] --set render.fps=20 "
                                  "--set 'expect={joint_error_final_rad: {max: 1}}' "
                                  "--set render.slow_motion=2.5 --set render.width=320 "
                                  "--set render.height=240");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  std::string out_;
};

TEST_F(VideoTest, FrameCountIsDurationTimesFpsTimesSlowMotion) {
  EXPECT_EQ(FrameCount(out_ + "/video.mp4"), std::lround(0.4 * 20 * 2.5));
  EXPECT_FALSE(fs::exists(out_ + "/video.mp4.partial.mp4"));
}

TEST_F(VideoTest, FirstFrameMatchesTheRendererAndRenderReproducesTheRun) {
  RenderSpec spec;
  spec.width = 320, spec.height = 240, spec.fps = 20, spec.slow_motion = 2.5;
  const auto decoded = DecodeFrame(out_ + "/video.mp4", 0, 320, 240);
  // Re-render the whole run from its saved states into another folder and compare frames.
  const std::string again = test::TempDir("video_again");
  fs::copy(out_ + "/scenario.yaml", again + "/scenario.yaml");
  fs::copy(out_ + "/timeseries.csv", again + "/timeseries.csv");
  const auto r = test::RunFtlab("render " + again);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(FrameCount(again + "/video.mp4"), FrameCount(out_ + "/video.mp4"));
  const int last = static_cast<int>(FrameCount(out_ + "/video.mp4")) - 1;
  EXPECT_LT(MeanAbsDiff(DecodeFrame(again + "/video.mp4", last, 320, 240),
                        DecodeFrame(out_ + "/video.mp4", last, 320, 240)),
            0.5);
  // First frame: within codec tolerance (H.264 + yuv420p chroma subsampling).
  const std::string single = test::TempDir("video_first");
  fs::copy(out_ + "/scenario.yaml", single + "/scenario.yaml");
  fs::copy(out_ + "/timeseries.csv", single + "/timeseries.csv");
  RenderOutputs frames;
  frames.frames_dir = single + "/frames";
  RenderSpec one = spec;
  one.slow_motion = 1.0 / (0.4 * 20);  // exactly one frame: t = 0
  RenderRun(single, one, frames);
  ASSERT_TRUE(fs::exists(single + "/frames/frame_00001.png"));
  // The PNG (lossless) of t = 0 against the MP4's frame 0.
  const std::string raw = single + "/f0.rgb";
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + single + "/frames/frame_00001.png' -f rawvideo "
                         "-pix_fmt rgb24 '" + raw + "'").c_str()), 0);
  const std::string png = test::ReadFile(raw);
  EXPECT_LT(MeanAbsDiff(std::vector<unsigned char>(png.begin(), png.end()), decoded), 4.0);
}

TEST_F(VideoTest, PlotsScriptWritesItsFiles) {
  const auto r = test::RunFtlab("run scenarios/fig5_torque.yaml --out " + out_ + "_plots --plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"position.png", "joints.png", "force.png", "torque.png", "moduli.png"}) {
    EXPECT_GT(fs::file_size(out_ + "_plots/plots/" + f), 1000u) << f;
  }
}

// A shipped run (Run::kScenario), rendered with its defaults: the side camera and the contact
// overlays.
template <class Run>
class LoggedRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // No test is current here: a name of this process's own (ctest runs each test alone).
    dir_ = new std::string(test::TempDir(std::string(Run::kName) + "_" + std::to_string(getpid())));
    const auto r = test::RunFtlab(std::string("run ") + Run::kScenario + " --out " + *dir_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The logged rows, read here on their own (no ftlab code).
    std::ifstream in(*dir_ + "/timeseries.csv");
    std::string line;
    std::getline(in, line);
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) names_.push_back(c.substr(0, c.find('[')));
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::stringstream ls(line);
      for (std::string v; std::getline(ls, v, ',');) row.push_back(std::strtod(v.c_str(), nullptr));
      rows_.push_back(row);
    }
  }
  static double At(size_t row, const std::string& name) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    EXPECT_NE(it, names_.end()) << name;
    return rows_[row][it - names_.begin()];
  }
  static Vec3 At3(size_t row, const std::string& base) {
    return Vec3(At(row, base + "x"), At(row, base + "y"), At(row, base + "z"));
  }
  // The frame at t with the scenario's render settings at 640 x 480 without MSAA.
  static RenderedFrame Frame(double t) {
    RenderSpec spec = LoadScenario(*dir_ + "/scenario.yaml").render;
    spec.width = kW;
    spec.height = kH;
    spec.multisample = false;
    return RenderFrameAt(*dir_, spec, t);
  }
  static Vec2 Project(const RenderedFrame& f, const Vec3& p) {
    double x = 0, y = 0;
    EXPECT_TRUE(ProjectToImage(f.view.free, ArmModel::Load(test::ShippedArm()).model()->vis.global.fovy,
                               kW, kH, p, &x, &y));
    return Vec2(x, y);
  }
  // Pixels of colour rgb within `radius` px of `at`, and the nearest one's distance.
  static std::pair<int, double> Near(const RenderedFrame& f, const float rgb[3], const Vec2& at,
                                     double radius) {
    int n = 0;
    double nearest = 1e9;
    const double cmax = std::max({rgb[0], rgb[1], rgb[2]});
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const double d = (Vec2(x, y) - at).norm();
        if (d > radius) continue;
        const unsigned char* p = &f.rgb[(static_cast<size_t>(y) * kW + x) * 3];
        const double pmax = std::max({p[0], p[1], p[2]}) / 255.0;
        if (pmax < 0.25) continue;
        bool ok = true;
        for (int c = 0; c < 3 && ok; ++c) ok = std::abs(p[c] / 255.0 / pmax - rgb[c] / cmax) < 0.12;
        if (!ok) continue;
        ++n;
        nearest = std::min(nearest, d);
      }
    }
    return {n, nearest};
  }
  static constexpr int kW = 640, kH = 480;
  inline static std::string* dir_ = nullptr;
  inline static std::vector<std::string> names_;
  inline static std::vector<std::vector<double>> rows_;
};

// A press on the top face with a side load.
struct PressTop {
  static constexpr const char* kScenario = "examples/scenarios/press_top.yaml";
  static constexpr const char* kName = "press_top";
};
using ContactOverlayTest = LoggedRunTest<PressTop>;

// Force control with motion along a line on the face.
struct FollowLine {
  static constexpr const char* kScenario = "scenarios/follow_line.yaml";
  static constexpr const char* kName = "follow_line";
};
using PathOverlayTest = LoggedRunTest<FollowLine>;

TEST_F(ContactOverlayTest, ArrowsMarkerAndLoadAreDrawnWhereTheyAct) {
  using namespace overlay_colour;
  const RenderedFrame f = Frame(0.5);  // pressing, the 5 N side push fully on
  ASSERT_GT(At(f.row, "n_contacts"), 0);
  ASSERT_NEAR(At3(f.row, "load_F_W").y(), 5.0, 1e-9);
  const Vec2 c = Project(f, At3(f.row, "contact_"));  // base frame = world in arm6.xml
  ASSERT_TRUE(c.x() > 0 && c.x() < kW && c.y() > 0 && c.y() < kH);
  // The contact marker is around the contact point.
  const auto marker = Near(f, kContact, c, 40);
  EXPECT_GT(marker.first, 100);
  EXPECT_LT(marker.second, 15);
  // The measured and commanded force arrows stand beside the tool (4 and 6.8 cm off it), their
  // heads at the surface; 15 N at the rule's 1 N per cm (15 N / 12 cm -> 1-2-5) is 15 cm long.
  const double per_px = (Project(f, At3(f.row, "contact_") + Vec3(0, 0.15, 0)) - c).norm() / 0.15;
  for (const float* rgb : {kForceMeasured, kForceCommanded}) {
    const auto near = Near(f, rgb, c, 0.11 * per_px);
    EXPECT_GT(near.first, 150);
    EXPECT_GT(near.second, 0.02 * per_px);  // beside the tool, not on it
    EXPECT_LT(near.second, 0.09 * per_px);
    const auto tall = Near(f, rgb, c, 0.22 * per_px);
    EXPECT_GT(tall.first, near.first + 200) << "shorter than 15 cm";
  }
  // The load arrow points at the TCP, its head 30 mm short of it (the tool's radius + 10 mm).
  const Vec2 tcp = Project(f, At3(f.row, "tcp_"));
  const auto load = Near(f, kLoad, tcp, 0.1 * per_px);
  EXPECT_GT(load.first, 100);
  EXPECT_NEAR(load.second, 0.03 * per_px, 0.015 * per_px);
}

TEST_F(ContactOverlayTest, NothingIsDrawnForWhatDoesNotAct) {
  using namespace overlay_colour;
  const Vec2 centre(kW / 2.0, kH / 2.0);
  // Before the touch: no contact marker (nor its legend line).
  const RenderedFrame before = Frame(0.1);
  ASSERT_TRUE(std::isnan(At(before.row, "contact_x")));
  EXPECT_LT(Near(before, kContact, centre, 1e4).first, 5);
  // In contact before the load starts: no load arrow (nor its legend line).
  size_t row = 0;
  while (row < rows_.size() && !(At(row, "n_contacts") > 0)) ++row;
  const RenderedFrame touched = Frame(At(row, "t") + 0.02);
  ASSERT_EQ(At3(touched.row, "load_F_W").norm(), 0.0);
  EXPECT_LT(Near(touched, kLoad, centre, 1e4).first, 5);
  EXPECT_GT(Near(touched, kContact, centre, 1e4).first, 100);
}

TEST_F(ContactOverlayTest, SideCameraFramesTheToolLargeAndWhole) {
  const RenderedFrame f = Frame(0.5);
  // The tool from the TCP to the FT site (120 mm along -a, a = R_BT z; R_BT = Rz Ry Rx of the
  // logged RPY) projects inside the image and is long enough to read (it was ~20 px).
  const double r = At(f.row, "tcp_roll"), p = At(f.row, "tcp_pitch"), y = At(f.row, "tcp_yaw");
  const Vec3 a(std::cos(y) * std::sin(p) * std::cos(r) + std::sin(y) * std::sin(r),
               std::sin(y) * std::sin(p) * std::cos(r) - std::cos(y) * std::sin(r),
               std::cos(p) * std::cos(r));
  const Vec3 tcp = At3(f.row, "tcp_");
  const Vec2 t0 = Project(f, tcp), t1 = Project(f, tcp - 0.12 * a);
  for (const Vec2& q : {t0, t1}) {
    EXPECT_GT(q.x(), 0.05 * kW);
    EXPECT_LT(q.x(), 0.95 * kW);
    EXPECT_GT(q.y(), 0.05 * kH);
    EXPECT_LT(q.y(), 0.95 * kH);
  }
  EXPECT_GT((t1 - t0).norm(), 120);
  // From the side: the view is horizontal within the preset's 20 deg and across the force (-z)
  // and the load (+y): along x.
  EXPECT_DOUBLE_EQ(f.view.free.elevation, -20.0);
  EXPECT_NEAR(std::abs(std::cos(f.view.free.azimuth * M_PI / 180)), 1.0, 1e-9);
}

// The planned path (green) is drawn over its whole length from the start, the TCP's trace (violet)
// only where the TCP has been: mid-way along the 10 cm line, violet lies at its start and not at its
// end, green at its end; before the motion there is no violet. Points are the logged planned
// positions (tcp_ref_*), 2.5 mm off the face along -F_p, projected with MuJoCo's conventions.
TEST_F(PathOverlayTest, PlannedPathAndTraceAreDrawnWhereTheyLie) {
  using namespace overlay_colour;
  size_t first = 0, last = 0;
  for (size_t i = 0; i < rows_.size(); ++i) {
    if (!(At(i, "path_v") > 0)) continue;
    if (!first) first = i;
    last = i;
  }
  ASSERT_GT(last, first);
  const double t_mid = 0.5 * (At(first, "t") + At(last, "t"));
  const RenderedFrame f = Frame(t_mid);
  auto off = [&](size_t row) -> Vec3 {
    return At3(row, "tcp_ref_") - 0.0025 * At3(row, "F_p").normalized();
  };
  const Vec2 start = Project(f, off(first) + 0.2 * (off(last) - off(first)));
  const Vec2 end = Project(f, off(first) + 0.9 * (off(last) - off(first)));
  for (const Vec2& q : {start, end}) ASSERT_TRUE(q.x() > 0 && q.x() < kW && q.y() > 0 && q.y() < kH);
  EXPECT_GT(Near(f, kPathTravelled, start, 6).first, 3);
  EXPECT_LT(Near(f, kPathTravelled, end, 6).first, 1);
  EXPECT_GT(Near(f, kPathPlanned, end, 6).first, 3);
  const RenderedFrame before = Frame(At(first, "t") - 0.05);
  EXPECT_LT(Near(before, kPathTravelled, Vec2(kW / 2.0, kH / 2.0), 1e4).first, 1);
  EXPECT_GT(Near(before, kPathPlanned, Project(before, off(last)), 6).first, 3);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// A replayed screw run turns the nut as the physics did: the part's watched hinge takes the
// logged `screw_q` of each row (MuJoCo's own qpos of the joint named in the scenario).
TEST(Replay, TheScrewsNutTakesItsLoggedAngle) {
  const std::string out = test::TempDir("replay_nut");
  const auto r = test::RunFtlab("run scenarios/screw.yaml --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Scenario s = LoadScenarioForReplay(out + "/scenario.yaml");
  const ArmModel arm = ArmModel::Load(s.model);
  const RunSeries series = ReadRunSeries(out + "/timeseries.csv");
  JointColumns cols(series);
  cols.AttachProbes(s, arm, series);
  ASSERT_EQ(cols.probes.size(), 1u);
  const int j = mj_name2id(arm.model(), mjOBJ_JOINT, "nut_hinge");
  ASSERT_GE(j, 0);
  EXPECT_EQ(cols.probes[0].second, arm.model()->jnt_qposadr[j]);
  const int col = series.Col("screw_q");
  MjDataPtr d = arm.MakeData();
  int turned = 0;
  for (size_t i = 0; i < series.rows.size(); i += series.rows.size() / 10) {
    ReplayRow(arm, cols, series.rows[i], d.get());
    EXPECT_EQ(d->qpos[arm.model()->jnt_qposadr[j]], series.rows[i][col]) << i;
    turned += std::abs(series.rows[i][col]) > 1.0;
  }
  EXPECT_GT(turned, 3);  // the nut does turn (a turn and more over the run)
}

}  // namespace
}  // namespace ftlab
