// H.264 video through the FFmpeg libraries: libx264 (libavcodec), yuv420p,
// MP4 with the index at the front (faststart) so browsers play it while it
// loads. The file is written as PATH.partial and renamed to PATH only when
// complete; a writer destroyed before finish() removes the partial file.
// Encoding runs on its own thread, overlapping the rendering of the next frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "conav/render/offscreen.hpp"

namespace conav::render {

struct VideoOptions {
  int width = 640, height = 480;
  double fps = 30.0;
  int crf = 23;                      ///< x264 constant rate factor (lower: better, bigger)
  std::string preset = "veryfast";   ///< x264 preset
  /// Encoder threads. Fixed (not "auto") so that the bytes do not depend on the
  /// machine's core count: same frames, same options, same libraries → same file.
  int threads = 2;
};

/// Frame rates accepted: (0, 240] frames per second.
inline constexpr double kMaxFps = 240.0;
/// Throws RenderError naming the option.
void checkVideoOptions(const VideoOptions& options);

class VideoWriter {
 public:
  /// Opens PATH.partial and the encoder. Throws RenderError (unwritable path,
  /// no H.264 encoder, bad options).
  VideoWriter(std::filesystem::path path, VideoOptions options);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Queues one frame: RGB, rows bottom to top (as OpenGL reads them),
  /// width·height·3 bytes; copied, so the caller may reuse its buffer. Throws
  /// RenderError if the encoder has failed.
  void addFrameBottomUp(const std::uint8_t* rgb);
  /// Flushes the encoder, writes the index (moved to the front) and renames
  /// PATH.partial to PATH. Throws RenderError.
  void finish();

  std::int64_t frames() const;
  const std::string& encoderName() const;
  const std::filesystem::path& path() const;
  /// Seconds spent converting and encoding (on the encoder thread).
  double encodeSeconds() const;
  /// Per frame, after finish().
  const std::vector<double>& frameEncodeSeconds() const;

 private:
  struct Impl;
  void open();
  std::unique_ptr<Impl> impl_;
};

/// What a video file holds, read back with libavformat.
struct VideoInfo {
  std::string container;   ///< e.g. "mov,mp4,m4a,3gp,3g2,mj2"
  std::string codec;       ///< e.g. "h264"
  std::string profile;     ///< e.g. "High"
  std::string pix_fmt;     ///< e.g. "yuv420p"
  int width = 0, height = 0;
  std::int64_t frames = 0; ///< video packets demuxed (one per frame)
  double fps = 0.0;        ///< average frame rate
  double duration_s = 0.0;
  bool faststart = false;  ///< the 'moov' box precedes 'mdat'
};

/// Throws RenderError when the file does not open as a video.
VideoInfo probeVideo(const std::filesystem::path& path);

/// Decodes frame `index` (0-based) to RGB. Throws RenderError.
Image decodeVideoFrame(const std::filesystem::path& path, std::int64_t index);

}  // namespace conav::render
