// Off-screen rendering and video (ctest label "render"; built only with TELEOP_WITH_RENDER).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>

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

}  // namespace
}  // namespace teleop::app
