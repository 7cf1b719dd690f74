// Off-screen rendering and video (ctest label "render"; built only with TELEOP_WITH_RENDER).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/render/offscreen_recorder.h"
#include "app/render/osmesa_context.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_handles.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

// a red slab above the horizon and a green one below it, seen straight on
constexpr const char* kTwoColours = R"(
<mujoco>
  <visual><global offwidth="64" offheight="48"/><headlight ambient="1 1 1" diffuse="0 0 0"/></visual>
  <worldbody>
    <geom type="box" pos="2 0 0.5" size="0.05 3 0.5" rgba="1 0 0 1"/>
    <geom type="box" pos="2 0 -0.5" size="0.05 3 0.5" rgba="0 1 0 1"/>
    <camera name="look" pos="0 0 0" xyaxes="0 -1 0 0 0 1"/>
  </worldbody>
</mujoco>)";

struct Rgb {
  double r, g, b;
};

Rgb MeanOfRows(const std::vector<unsigned char>& image, int width, int row0, int row1) {
  Rgb sum{0, 0, 0};
  for (int y = row0; y < row1; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = &image[3 * (y * width + x)];
      sum.r += p[0];
      sum.g += p[1];
      sum.b += p[2];
    }
  }
  const double n = static_cast<double>((row1 - row0) * width);
  return {sum.r / n, sum.g / n, sum.b / n};
}

class RenderTest : public ::testing::Test {
 protected:
  testing::MujocoWarningGuard guard_;
  OsMesaContext gl_;
};

TEST_F(RenderTest, WhatIsUpInTheSceneIsInTheTopRowsOfTheImage) {
  const MjModelPtr model = LoadMjcf(testing::WriteTempFile("two_colours.xml", kTwoColours));
  const MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  RecorderSpec spec;
  spec.width = 64;
  spec.height = 48;
  spec.camera.name = "look";
  OffscreenRecorder recorder(*model, spec);
  std::vector<unsigned char> image;
  recorder.Render(data.get(), FrameDecorations{}, &image);
  ASSERT_EQ(image.size(), 64u * 48u * 3u);
  const Rgb top = MeanOfRows(image, 64, 0, 12);
  const Rgb bottom = MeanOfRows(image, 64, 36, 48);
  // red on top, green below: a missing or doubled row flip swaps them
  EXPECT_GT(top.r, 100);
  EXPECT_GT(top.r, 3 * top.g);
  EXPECT_GT(bottom.g, 100);
  EXPECT_GT(bottom.g, 3 * bottom.r);
  EXPECT_TRUE(guard_.Warnings(data.get()).empty());
}

TEST_F(RenderTest, ALargerFrameThanTheModelDeclaresIsAnError) {
  const MjModelPtr model = LoadMjcf(testing::WriteTempFile("two_colours.xml", kTwoColours));
  RecorderSpec spec;
  spec.width = 128;  // the model declares 64x48
  spec.height = 48;
  try {
    OffscreenRecorder recorder(*model, spec);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("offwidth"), std::string::npos) << e.what();
  }
}

TEST_F(RenderTest, AnUnknownCameraIsAnError) {
  const MjModelPtr model = LoadMjcf(testing::WriteTempFile("two_colours.xml", kTwoColours));
  RecorderSpec spec;
  spec.width = 64;
  spec.height = 48;
  spec.camera.name = "nowhere";
  EXPECT_THROW(OffscreenRecorder(*model, spec), RenderError);
}

// ffprobe's view of a video: codec, size, pixel format, decoded frame count
std::string Probe(const std::string& path) {
  const std::string command =
      "ffprobe -v error -count_frames -show_entries "
      "stream=codec_name,width,height,pix_fmt,nb_read_frames "
      "-of default=nw=1 '" +
      path + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buffer[256];
  while (pipe && fgets(buffer, sizeof(buffer), pipe.get())) out += buffer;
  return out;
}

TEST(RenderVideoTest, AOneSecondRunGivesA30FrameH264Video) {
  RunOptions options;
  options.out_dir = ::testing::TempDir() + "/render_video";
  options.render = true;
  options.plots = false;
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/free_motion.yaml", {"duration_s=1.0"});
  const RunResult result = RunScenario(scenario, options);
  EXPECT_EQ(FigureValue(result.figures, "render.frames"), 30.0);
  const std::string probe = Probe(options.out_dir + "/video.mp4");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=640"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=480"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  const std::size_t at = probe.find("nb_read_frames=");
  ASSERT_NE(at, std::string::npos) << probe;
  const int frames = std::stoi(probe.substr(at + 15));
  EXPECT_NEAR(frames, 30, 1);
  std::ifstream partial(options.out_dir + "/video.mp4.partial");
  EXPECT_FALSE(partial.good());
}

// the raw RGB bytes (rgb24) of every frame ffmpeg decodes from `input` with `options` before -i
std::vector<unsigned char> DecodeRgb(const std::string& options, const std::string& input) {
  const std::string command =
      "ffmpeg -v error " + options + " -i '" + input + "' -f rawvideo -pix_fmt rgb24 -";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::vector<unsigned char> bytes;
  unsigned char buffer[1 << 16];
  std::size_t n = 0;
  while (pipe && (n = fread(buffer, 1, sizeof(buffer), pipe.get())) > 0) {
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  return bytes;
}

// renders/reference/box_press_3s.png, the frame the README shows, is frame 90 (t = 3.00 s) of
// `teleop run scenarios/box_press.yaml --render`: a box_press cut at 3.02 s ends on that frame (one
// cut at 3.00 s stops a tick short of it), and what the current model, scene and recorder draw
// there must still look like it. Both pictures went through H.264 once, in different places of
// their videos, so they agree closely but not bit for bit: measured 30 samples more than 48
// levels apart and a mean difference of 0.10; the frame at 3.50 s differs from it by 1171 and
// 0.34.
TEST(RenderVideoTest, TheReadmeFrameIsWhatBoxPressRendersAtThreeSeconds) {
  RunOptions options;
  options.out_dir = ::testing::TempDir() + "/render_reference";
  options.render = true;
  options.plots = false;
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml", {"duration_s=3.02"});
  RunScenario(scenario, options);
  constexpr std::size_t kFrameBytes = 640 * 480 * 3;
  // the last frames of the video (seeking from its end decodes only the final GOP's tail)
  const std::vector<unsigned char> tail = DecodeRgb("-sseof -0.5", options.out_dir + "/video.mp4");
  ASSERT_GE(tail.size(), kFrameBytes);
  ASSERT_EQ(tail.size() % kFrameBytes, 0u);
  const std::vector<unsigned char> rendered(tail.end() - kFrameBytes, tail.end());
  const std::vector<unsigned char> reference =
      DecodeRgb("", SourceTreeRoot() + "/renders/reference/box_press_3s.png");
  ASSERT_EQ(reference.size(), kFrameBytes);
  double sum = 0.0;
  std::size_t far = 0;
  for (std::size_t i = 0; i < kFrameBytes; ++i) {
    const int d = std::abs(rendered[i] - reference[i]);
    sum += d;
    far += d > 48;
  }
  // a moved arm, another material or camera, a missing overlay shifts thousands of samples far
  EXPECT_LT(sum / kFrameBytes, 0.25);
  EXPECT_LT(far, 300u) << "samples more than 48 levels apart";
}

}  // namespace
}  // namespace teleop::app
