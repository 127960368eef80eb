#include "conav/render/image_io.hpp"

#include <lodepng.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace fs = std::filesystem;

namespace conav::render {

void writePng(const fs::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw RenderError(path.string() + ": refusing to write an empty or malformed image");
  unsigned char* png = nullptr;
  std::size_t size = 0;
  const unsigned rc = lodepng_encode_memory(&png, &size, image.rgb.data(), static_cast<unsigned>(image.width),
                                            static_cast<unsigned>(image.height), LCT_RGB, 8);
  if (rc != 0) {
    std::free(png);
    throw RenderError(path.string() + ": PNG encoding failed: " + lodepng_error_text(rc));
  }
  const fs::path tmp = path.string() + ".partial";
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) {
      out.write(reinterpret_cast<const char*>(png), static_cast<std::streamsize>(size));
      out.flush();
      ok = static_cast<bool>(out);
    }
  }
  std::free(png);
  std::error_code ec;
  if (!ok) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw RenderError("cannot write '" + path.string() + "': " + why + " (choose a writable output folder)");
  }
  fs::rename(tmp, path, ec);
  if (ec) throw RenderError("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
}

Image readPng(const fs::path& path) {
  if (!fs::exists(path)) throw RenderError(path.string() + ": no such PNG");
  unsigned char* data = nullptr;
  unsigned w = 0, h = 0;
  const unsigned rc = lodepng_decode_file(&data, &w, &h, path.c_str(), LCT_RGB, 8);
  if (rc != 0) {
    std::free(data);
    throw RenderError(path.string() + ": not a readable PNG: " + lodepng_error_text(rc));
  }
  Image img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.rgb.assign(data, data + static_cast<std::size_t>(w) * h * 3);
  std::free(data);
  return img;
}

ImageDiff compareImages(const Image& expected, const Image& actual, int tol) {
  ImageDiff d;
  d.same_size = expected.width == actual.width && expected.height == actual.height &&
                expected.rgb.size() == actual.rgb.size();
  if (!d.same_size) {
    d.visual = actual;
    return d;
  }
  d.pixels = static_cast<std::int64_t>(expected.width) * expected.height;
  d.visual.width = expected.width;
  d.visual.height = expected.height;
  d.visual.rgb.resize(expected.rgb.size());
  for (std::size_t i = 0; i < expected.rgb.size(); i += 3) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(expected.rgb[i + c]) - int(actual.rgb[i + c])));
    d.max_channel_diff = std::max(d.max_channel_diff, worst);
    if (worst > tol) {
      ++d.mismatched;
      d.visual.rgb[i] = 255;
      d.visual.rgb[i + 1] = 0;
      d.visual.rgb[i + 2] = 0;
    } else {
      for (std::size_t c = 0; c < 3; ++c)
        d.visual.rgb[i + c] = static_cast<std::uint8_t>(160 + expected.rgb[i + c] * 95 / 255);
    }
  }
  return d;
}

}  // namespace conav::render
