// render::VideoWriter: H.264 / yuv420p / MP4 with faststart, read back with
// libavformat; the frame count, size, orientation and colours; deterministic
// bytes; and no file left posing as a video when anything goes wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "conav/render/video.hpp"

#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;

namespace {

fs::path tempDir(const std::string& name) { return conav::test::freshDir("conav_video_" + name); }

// The size and rate of the test videos.
render::VideoOptions small() {
  render::VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 30;
  return o;
}

// Bottom-up RGB (OpenGL order): the top half red, the bottom half blue, and a
// white bar whose column moves with the frame index.
std::vector<std::uint8_t> testFrame(int w, int h, int index) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int gl_row = 0; gl_row < h; ++gl_row) {
    const bool top = gl_row >= h / 2;  // OpenGL row 0 is the bottom of the image
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = rgb.data() + 3 * (static_cast<std::size_t>(gl_row) * w + x);
      const bool bar = std::abs(x - (index * 4) % w) < 6;
      p[0] = bar ? 255 : top ? 220 : 20;
      p[1] = bar ? 255 : 30;
      p[2] = bar ? 255 : top ? 20 : 220;
    }
  }
  return rgb;
}

void writeVideo(const fs::path& path, int frames, render::VideoOptions o) {
  render::VideoWriter w(path, o);
  for (int i = 0; i < frames; ++i) w.addFrameBottomUp(testFrame(o.width, o.height, i).data());
  w.finish();
}

}  // namespace

TEST(Video, OpensWithTheExpectedCodecSizeAndFrameCount) {
  const fs::path dir = tempDir("probe");
  writeVideo(dir / "v.mp4", 45, small());
  ASSERT_TRUE(fs::exists(dir / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4.partial"));
  const render::VideoInfo info = render::probeVideo(dir / "v.mp4");
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pix_fmt, "yuv420p");
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.frames, 45);
  EXPECT_NEAR(info.fps, 30.0, 1e-9);
  EXPECT_NEAR(info.duration_s, 1.5, 0.05);
  EXPECT_TRUE(info.faststart) << "moov must precede mdat for browsers to start playing early";
  EXPECT_NE(info.container.find("mp4"), std::string::npos);
}

TEST(Video, FramesDecodeUprightWithTheirColours) {
  const fs::path dir = tempDir("decode");
  writeVideo(dir / "v.mp4", 12, small());
  const render::Image f = render::decodeVideoFrame(dir / "v.mp4", 10);
  ASSERT_EQ(f.width, 320);
  ASSERT_EQ(f.height, 240);
  const std::uint8_t* top = f.at(300, 20);
  const std::uint8_t* bottom = f.at(300, 220);
  EXPECT_GT(top[0], 170);  // red on top: rows were flipped from OpenGL order
  EXPECT_LT(top[2], 70);
  EXPECT_GT(bottom[2], 170);
  EXPECT_LT(bottom[0], 70);
  const std::uint8_t* bar = f.at(40, 60);  // frame 10's bar at column 40
  EXPECT_GT(bar[0] + bar[1] + bar[2], 600);
  EXPECT_THROW(render::decodeVideoFrame(dir / "v.mp4", 12), render::RenderError);
}

TEST(Video, SameFramesGiveTheSameBytes) {
  const fs::path dir = tempDir("determinism");
  writeVideo(dir / "a.mp4", 40, small());
  writeVideo(dir / "b.mp4", 40, small());
  const std::string a = slurp(dir / "a.mp4"), b = slurp(dir / "b.mp4");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "two encodings of the same frames differ";
}

TEST(Video, FrameRateIsTheOneAskedFor) {
  const fs::path dir = tempDir("fps");
  render::VideoOptions o = small();
  o.fps = 12.5;
  writeVideo(dir / "v.mp4", 25, o);
  const render::VideoInfo info = render::probeVideo(dir / "v.mp4");
  EXPECT_NEAR(info.fps, 12.5, 1e-6);
  EXPECT_NEAR(info.duration_s, 2.0, 0.1);
}

TEST(Video, AnUnfinishedWriterLeavesNothingBehind) {
  const fs::path dir = tempDir("unfinished");
  {
    render::VideoWriter w(dir / "v.mp4", small());
    for (int i = 0; i < 10; ++i) w.addFrameBottomUp(testFrame(320, 240, i).data());
    EXPECT_TRUE(fs::exists(dir / "v.mp4.partial"));  // written under a temporary name...
  }  // ...and removed when the writer goes without finish() (an exception, a crash of the episode)
  EXPECT_FALSE(fs::exists(dir / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4.partial"));
}

TEST(Video, UnwritablePathsFailClearlyAndCreateNothing) {
  const fs::path dir = tempDir("unwritable");
  const fs::path missing = dir / "no" / "such" / "folder" / "v.mp4";
  try {
    render::VideoWriter w(missing, small());
    FAIL() << "a video in a missing folder was accepted";
  } catch (const render::RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "no"));
  std::ofstream(dir / "file") << "x";  // a file where a folder should be
  EXPECT_THROW(render::VideoWriter(dir / "file" / "v.mp4", small()), render::RenderError);
  EXPECT_FALSE(fs::exists(dir / "file" / "v.mp4.partial"));
}

TEST(Video, BadOptionsNameTheOption) {
  const fs::path dir = tempDir("options");
  for (double fps : {0.0, -30.0, 1000.0, std::nan("")}) {
    render::VideoOptions o = small();
    o.fps = fps;
    try {
      render::VideoWriter w(dir / "v.mp4", o);
      FAIL() << "fps " << fps << " accepted";
    } catch (const render::RenderError& e) {
      EXPECT_NE(std::string(e.what()).find("--fps"), std::string::npos) << e.what();
    }
  }
  render::VideoOptions o = small();
  o.width = 321;
  EXPECT_THROW(render::VideoWriter(dir / "v.mp4", o), render::RenderError);
  EXPECT_FALSE(fs::exists(dir / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4.partial"));
  EXPECT_THROW(render::probeVideo(dir / "v.mp4"), render::RenderError);
  std::ofstream(dir / "junk.mp4") << "not a video at all";
  EXPECT_THROW(render::probeVideo(dir / "junk.mp4"), render::RenderError);
}
