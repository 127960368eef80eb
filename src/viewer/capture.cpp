#include "capture.hpp"

#include <lodepng.h>

#include <algorithm>
#include <cstring>
#include <ctime>

namespace fs = std::filesystem;

namespace conav::viewer {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

fs::path uniquePath(const fs::path& base, const std::string& ext) {
  fs::path p = base.string() + ext;
  for (int i = 2; fs::exists(p); ++i) p = base.string() + "-" + std::to_string(i) + ext;
  return p;
}

fs::path RecordingNames::next(const fs::path& record_dir, const std::string& stem) {
  const fs::path base = record_dir / (stem + "-" + timestamp());
  fs::path dir = uniquePath(base);
  for (int i = 2; std::find(issued_.begin(), issued_.end(), dir) != issued_.end(); ++i)
    dir = uniquePath(base.string() + "-" + std::to_string(i));
  issued_.push_back(dir);
  return dir;
}

std::string saveScreenshot(const fs::path& path, const mjrRect& vp, const mjrContext* context) {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(vp.width) * static_cast<std::size_t>(vp.height) * 3);
  mjr_readPixels(rgb.data(), nullptr, vp, context);
  const std::size_t row = static_cast<std::size_t>(vp.width) * 3;
  std::vector<unsigned char> top_down(rgb.size());
  for (int y = 0; y < vp.height; ++y)
    std::memcpy(top_down.data() + static_cast<std::size_t>(y) * row,
                rgb.data() + static_cast<std::size_t>(vp.height - 1 - y) * row, row);
  const unsigned err = lodepng_encode24_file(path.c_str(), top_down.data(), static_cast<unsigned>(vp.width),
                                             static_cast<unsigned>(vp.height));
  if (err != 0) return lodepng_error_text(err);
  return {};
}

}  // namespace conav::viewer
