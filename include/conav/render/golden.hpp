// Golden keyframes: the two showcase episodes (configs/scenarios/showcase_*.yaml
// with configs/paper.yaml, kinematic plant, pilot operator, NH-RRT*, seed 1)
// re-run deterministically, rendered at 640×480 (the video default: the HUD
// is sized for it) and stored halved, 320×240. renders/ holds the
// reference PNGs; tests/render/test_golden.cpp compares against them and
// `conav render --update-goldens` rewrites them on purpose.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "conav/render/image_io.hpp"
#include "conav/render/offscreen.hpp"

namespace conav::render {

inline constexpr int kGoldenRenderWidth = 640;
inline constexpr int kGoldenRenderHeight = 480;
inline constexpr int kGoldenWidth = kGoldenRenderWidth / 2;   ///< stored size: 2×2 box-filtered
inline constexpr int kGoldenHeight = kGoldenRenderHeight / 2;
inline constexpr double kGoldenFps = 10.0;
/// A pixel matches when every channel is within 16/255 of the golden one; a
/// frame matches when at most 0.2 % of its pixels (154 of 76 800) do not.
/// llvmpipe is deterministic on one machine; the slack absorbs rounding
/// differences between Mesa builds, not a moved robot or a missing overlay.
inline constexpr int kGoldenChannelTolerance = 16;
inline constexpr double kGoldenMaxMismatchFraction = 0.002;

struct GoldenCase {
  std::string name;              ///< e.g. "showcase_gap_top"
  std::string scenario;          ///< relative to the source tree
  Camera camera = Camera::Top;
  std::vector<double> times;     ///< keyframe times (s)
  bool summary = false;          ///< also the summary still
};

const std::vector<GoldenCase>& goldenCases();

/// Halves an image (each output pixel the mean of a 2×2 block, rounded).
Image halve(const Image& image);

struct GoldenFrame {
  std::string file;  ///< PNG name inside renders/
  Image image;
};

/// Re-runs the case's episode from the source tree's configs and renders its keyframes.
std::vector<GoldenFrame> renderGoldenCase(const GoldenCase& golden, const std::filesystem::path& source_dir);

}  // namespace conav::render
