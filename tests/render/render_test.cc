#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "render/renderer.h"
#include "render/replay.h"
#include "render/video.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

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
  CameraSpec cam;
  cam.track_tool = true;  // look at the TCP: it projects to the image centre
  cam.distance = 0.25;
  cam.azimuth = 90;  // from the side (-y): the workpiece is not between camera and tool
  cam.elevation = -10;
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
  CameraSpec cam;
  cam.lookat = Vec3(0.3, 0.0, 0.3);
  cam.distance = 1.5;
  cam.azimuth = 120;
  cam.elevation = -25;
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

}  // namespace
}  // namespace ftlab
