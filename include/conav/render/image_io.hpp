// PNG stills (lodepng) and the image comparison of the golden-frame tests.
#pragma once

#include <cstdint>
#include <filesystem>

#include "conav/render/offscreen.hpp"

namespace conav::render {

/// Writes an RGB PNG atomically (PATH.partial, then rename). Throws RenderError.
void writePng(const std::filesystem::path& path, const Image& image);

/// Reads a PNG as RGB. Throws RenderError naming the file.
Image readPng(const std::filesystem::path& path);

/// Per-pixel comparison: a pixel matches when each channel differs by at most
/// `channel_tolerance` (0–255).
struct ImageDiff {
  bool same_size = false;
  std::int64_t pixels = 0;       ///< pixels compared
  std::int64_t mismatched = 0;   ///< pixels beyond the tolerance
  int max_channel_diff = 0;
  double fraction() const { return pixels > 0 ? static_cast<double>(mismatched) / static_cast<double>(pixels) : 1.0; }
  /// Mismatches in red over a faded copy of `expected`.
  Image visual;
};

ImageDiff compareImages(const Image& expected, const Image& actual, int channel_tolerance);

}  // namespace conav::render
