// What the viewer keeps of a session: recording folders (R) named after the scenario and the time, and
// PNG screenshots of the window's framebuffer (F12, --screenshot).
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>
#include <vector>

namespace conav::viewer {

/// The local time as YYYYMMDD-HHMMSS.
std::string timestamp();

/// `base` + `ext`, or `base`-2 + `ext`, -3, ... : the first that does not exist.
std::filesystem::path uniquePath(const std::filesystem::path& base, const std::string& ext = "");

/// Names a fresh recording folder each time, also for several within one second (not created yet when named).
class RecordingNames {
 public:
  std::filesystem::path next(const std::filesystem::path& record_dir, const std::string& stem);

 private:
  std::vector<std::filesystem::path> issued_;  // folders named so far
};

/// Writes the viewport of the current framebuffer as a PNG (top row first); an empty string, or why not.
std::string saveScreenshot(const std::filesystem::path& path, const mjrRect& viewport, const mjrContext* context);

}  // namespace conav::viewer
