#include "conav/render/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <chrono>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace conav::render {

namespace {

std::string avError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

// Top-level MP4 boxes in file order: faststart puts 'moov' before 'mdat'.
bool moovBeforeMdat(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t offset = 0;
  const std::uint64_t size = fs::file_size(path);
  while (offset + 8 <= size) {
    in.seekg(static_cast<std::streamoff>(offset));
    unsigned char h[16];
    if (!in.read(reinterpret_cast<char*>(h), 8)) return false;
    std::uint64_t box = (std::uint64_t{h[0]} << 24) | (std::uint64_t{h[1]} << 16) | (std::uint64_t{h[2]} << 8) | h[3];
    const std::string type(reinterpret_cast<char*>(h + 4), 4);
    if (box == 1) {
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    }
    if (type == "moov") return true;
    if (type == "mdat") return false;
    if (box < 8) return false;
    offset += box;
  }
  return false;
}

// FFmpeg's own chatter (x264 statistics, muxer and demuxer notes) is not ours
// to print: failures reach us as return codes and become RenderErrors.
void quietFfmpeg() { av_log_set_level(AV_LOG_QUIET); }

}  // namespace

void checkVideoOptions(const VideoOptions& o) {
  checkResolution(o.width, o.height);
  if (!(o.fps > 0.0) || o.fps > kMaxFps || !std::isfinite(o.fps)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "--fps %g: must be in (0, %g] frames per second (e.g. --fps 30)", o.fps, kMaxFps);
    throw RenderError(buf);
  }
  if (o.crf < 0 || o.crf > 51) throw RenderError("crf " + std::to_string(o.crf) + ": must be in [0, 51] (x264)");
  if (o.threads < 1 || o.threads > 16)
    throw RenderError("encoder threads " + std::to_string(o.threads) + ": must be in [1, 16]");
}

struct VideoWriter::Impl {
  fs::path path, partial;
  VideoOptions options;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::string encoder;
  bool header_written = false, finished = false;
  std::int64_t next_pts = 0;
  double encode_s = 0.0;
  std::vector<double> frame_encode_s;

  // Encoder thread: frames travel in pooled buffers.
  std::thread worker;
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::vector<std::uint8_t>> queue, pool;
  bool stop = false;
  std::string error;  // first failure on the worker
  std::int64_t queued = 0;

  ~Impl() { release(); }

  void release() {
    if (worker.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        stop = true;
      }
      cv.notify_all();
      worker.join();
    }
    if (fmt != nullptr && fmt->pb != nullptr) avio_closep(&fmt->pb);
    if (fmt != nullptr) avformat_free_context(fmt);
    fmt = nullptr;
    avcodec_free_context(&enc);
    sws_freeContext(sws);
    sws = nullptr;
    av_frame_free(&frame);
    av_packet_free(&packet);
  }

  void check(int rc, const std::string& what) const {
    if (rc < 0) throw RenderError(partial.string() + ": " + what + ": " + avError(rc));
  }

  // Drains the encoder's packets into the file.
  void drain() {
    for (;;) {
      const int rc = avcodec_receive_packet(enc, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      check(rc, "encoding failed");
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(fmt, packet), "writing a frame failed (disk full?)");
    }
  }

  void encode(const std::uint8_t* rgb) {
    const auto t0 = std::chrono::steady_clock::now();
    check(av_frame_make_writable(frame), "no frame buffer");
    // OpenGL rows run bottom to top: start at the last row, negative stride.
    const int stride = 3 * options.width;
    const std::uint8_t* src[1] = {rgb + static_cast<std::size_t>(options.height - 1) * stride};
    const int src_stride[1] = {-stride};
    sws_scale(sws, src, src_stride, 0, options.height, frame->data, frame->linesize);
    frame->pts = next_pts++;
    check(avcodec_send_frame(enc, frame), "encoding failed");
    drain();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    encode_s += sec;
    frame_encode_s.push_back(sec);
  }

  void run() {
    for (;;) {
      std::vector<std::uint8_t> buf;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) return;  // stop requested and nothing left
        buf = std::move(queue.front());
        queue.pop_front();
      }
      if (error.empty()) {
        try {
          encode(buf.data());
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mutex);
          error = e.what();
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        pool.push_back(std::move(buf));
      }
      cv.notify_all();
    }
  }

  void waitIdle() {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return queue.empty() && pool.size() >= kBuffers; });
  }

  static constexpr std::size_t kBuffers = 3;
};

VideoWriter::VideoWriter(fs::path path, VideoOptions options) : impl_(std::make_unique<Impl>()) {
  checkVideoOptions(options);
  impl_->path = std::move(path);
  impl_->partial = impl_->path.string() + ".partial";
  impl_->options = options;
  try {
    open();
  } catch (...) {
    impl_->release();
    std::error_code ec;
    fs::remove(impl_->partial, ec);
    throw;
  }
}

void VideoWriter::open() {
  quietFfmpeg();
  Impl& v = *impl_;
  const VideoOptions& options = v.options;
  const std::string target = v.partial.string();

  const fs::path dir = v.path.has_parent_path() ? v.path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw RenderError("cannot write video '" + v.path.string() + "': folder '" + dir.string() +
                      "' does not exist or is not a folder (choose another --out)");

  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == nullptr)
    throw RenderError("this FFmpeg (libavcodec " + std::string(LIBAVCODEC_IDENT) +
                      ") has no H.264 encoder; install libavcodec with libx264 (Debian: libavcodec59)");
  v.encoder = codec->name;

  v.check(avformat_alloc_output_context2(&v.fmt, nullptr, "mp4", target.c_str()), "no MP4 muxer");
  // Bit-exact: no library version strings in the container, so equal frames give equal files.
  v.fmt->flags |= AVFMT_FLAG_BITEXACT;
  v.enc = avcodec_alloc_context3(codec);
  if (v.enc == nullptr) throw RenderError("avcodec_alloc_context3 failed (out of memory)");
  const AVRational rate = av_d2q(options.fps, 1001000);
  v.enc->width = options.width;
  v.enc->height = options.height;
  v.enc->time_base = av_inv_q(rate);
  v.enc->framerate = rate;
  v.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  v.enc->gop_size = std::max(1, static_cast<int>(std::lround(2.0 * options.fps)));  // a keyframe every 2 s: seekable
  v.enc->thread_count = options.threads;
  v.enc->color_range = AVCOL_RANGE_MPEG;
  v.enc->colorspace = AVCOL_SPC_BT709;
  v.enc->color_primaries = AVCOL_PRI_BT709;
  v.enc->color_trc = AVCOL_TRC_BT709;
  if ((v.fmt->oformat->flags & AVFMT_GLOBALHEADER) != 0) v.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (v.encoder == "libx264") {
    av_opt_set(v.enc->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(v.enc->priv_data, "profile", "high", 0);
    av_opt_set_double(v.enc->priv_data, "crf", options.crf, 0);
  }
  v.check(avcodec_open2(v.enc, codec, nullptr), "cannot open the " + v.encoder + " encoder");

  v.stream = avformat_new_stream(v.fmt, nullptr);
  if (v.stream == nullptr) throw RenderError("avformat_new_stream failed (out of memory)");
  v.stream->time_base = v.enc->time_base;
  v.stream->avg_frame_rate = rate;
  v.check(avcodec_parameters_from_context(v.stream->codecpar, v.enc), "bad stream parameters");

  v.frame = av_frame_alloc();
  v.packet = av_packet_alloc();
  if (v.frame == nullptr || v.packet == nullptr) throw RenderError("av_frame_alloc failed (out of memory)");
  v.frame->format = AV_PIX_FMT_YUV420P;
  v.frame->width = options.width;
  v.frame->height = options.height;
  v.check(av_frame_get_buffer(v.frame, 0), "no frame buffer");
  v.sws = sws_getContext(options.width, options.height, AV_PIX_FMT_RGB24, options.width, options.height,
                         AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (v.sws == nullptr) throw RenderError("sws_getContext failed for RGB24 to yuv420p");
  // Full-range RGB in, limited-range BT.709 YUV out (what the stream is tagged with).
  sws_setColorspaceDetails(v.sws, sws_getCoefficients(SWS_CS_DEFAULT), 1, sws_getCoefficients(SWS_CS_ITU709), 0, 0,
                           1 << 16, 1 << 16);

  const int rc = avio_open(&v.fmt->pb, target.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0)
    throw RenderError("cannot write video '" + target + "': " + avError(rc) + " (choose a writable --out)");
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", "+faststart", 0);
  const int hr = avformat_write_header(v.fmt, &mux);
  av_dict_free(&mux);
  if (hr < 0) throw RenderError("cannot start video '" + target + "': " + avError(hr));
  v.header_written = true;
  for (std::size_t i = 0; i < Impl::kBuffers; ++i)
    v.pool.emplace_back(static_cast<std::size_t>(options.width) * options.height * 3);
  v.worker = std::thread([&v] { v.run(); });
}

VideoWriter::~VideoWriter() {
  if (!impl_) return;
  const bool done = impl_->finished;
  const fs::path partial = impl_->partial;
  impl_->release();
  if (!done) {
    std::error_code ec;
    fs::remove(partial, ec);  // never leave a half-written file posing as a video
  }
}

void VideoWriter::addFrameBottomUp(const std::uint8_t* rgb) {
  Impl& v = *impl_;
  if (v.finished) throw RenderError(v.path.string() + ": frame added after finish()");
  std::vector<std::uint8_t> buf;
  {
    std::unique_lock<std::mutex> lock(v.mutex);
    v.cv.wait(lock, [&] { return !v.pool.empty() || !v.error.empty(); });
    if (!v.error.empty()) throw RenderError(v.error);
    buf = std::move(v.pool.front());
    v.pool.pop_front();
  }
  std::memcpy(buf.data(), rgb, buf.size());
  {
    std::lock_guard<std::mutex> lock(v.mutex);
    v.queue.push_back(std::move(buf));
    ++v.queued;
  }
  v.cv.notify_all();
}

void VideoWriter::finish() {
  Impl& v = *impl_;
  if (v.finished) return;
  v.waitIdle();
  {
    std::lock_guard<std::mutex> lock(v.mutex);
    v.stop = true;
  }
  v.cv.notify_all();
  v.worker.join();
  if (!v.error.empty()) throw RenderError(v.error);
  v.check(avcodec_send_frame(v.enc, nullptr), "flushing the encoder failed");
  v.drain();
  v.check(av_write_trailer(v.fmt), "finishing the MP4 failed (disk full?)");
  v.check(avio_closep(&v.fmt->pb), "closing the file failed (disk full?)");
  std::error_code ec;
  fs::rename(v.partial, v.path, ec);
  if (ec) throw RenderError("cannot rename '" + v.partial.string() + "' to '" + v.path.string() + "': " + ec.message());
  v.finished = true;
}

std::int64_t VideoWriter::frames() const { return impl_->queued; }
const std::string& VideoWriter::encoderName() const { return impl_->encoder; }
const fs::path& VideoWriter::path() const { return impl_->path; }
double VideoWriter::encodeSeconds() const { return impl_->encode_s; }
const std::vector<double>& VideoWriter::frameEncodeSeconds() const { return impl_->frame_encode_s; }

namespace {

struct Input {
  AVFormatContext* fmt = nullptr;
  ~Input() { avformat_close_input(&fmt); }
};

int openVideo(const fs::path& path, Input& in) {
  quietFfmpeg();
  if (!fs::exists(path)) throw RenderError(path.string() + ": no such video");
  int rc = avformat_open_input(&in.fmt, path.c_str(), nullptr, nullptr);
  if (rc < 0) throw RenderError(path.string() + ": not a video libavformat can open: " + avError(rc));
  rc = avformat_find_stream_info(in.fmt, nullptr);
  if (rc < 0) throw RenderError(path.string() + ": no stream information: " + avError(rc));
  const int s = av_find_best_stream(in.fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s < 0) throw RenderError(path.string() + ": has no video stream");
  return s;
}

}  // namespace

VideoInfo probeVideo(const fs::path& path) {
  Input in;
  const int s = openVideo(path, in);
  const AVStream* st = in.fmt->streams[s];
  const AVCodecParameters* par = st->codecpar;
  VideoInfo info;
  info.container = in.fmt->iformat->name;
  info.codec = avcodec_get_name(par->codec_id);
  const char* profile = avcodec_profile_name(par->codec_id, par->profile);
  info.profile = profile != nullptr ? profile : "";
  const char* pix = av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format));
  info.pix_fmt = pix != nullptr ? pix : "";
  info.width = par->width;
  info.height = par->height;
  info.fps = st->avg_frame_rate.den != 0 ? av_q2d(st->avg_frame_rate) : 0.0;
  info.duration_s = in.fmt->duration > 0 ? static_cast<double>(in.fmt->duration) / AV_TIME_BASE : 0.0;
  AVPacket* pkt = av_packet_alloc();
  while (av_read_frame(in.fmt, pkt) >= 0) {
    if (pkt->stream_index == s) ++info.frames;
    av_packet_unref(pkt);
  }
  av_packet_free(&pkt);
  info.faststart = moovBeforeMdat(path);
  return info;
}

Image decodeVideoFrame(const fs::path& path, std::int64_t index) {
  Input in;
  const int s = openVideo(path, in);
  const AVCodecParameters* par = in.fmt->streams[s]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (codec == nullptr) throw RenderError(path.string() + ": no decoder for " + avcodec_get_name(par->codec_id));
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* sws = nullptr;
  Image img;
  std::int64_t seen = 0;
  std::string error;
  auto take = [&]() -> bool {  // true when the wanted frame was converted
    for (;;) {
      const int rc = avcodec_receive_frame(dec, frame);
      if (rc < 0) return false;
      if (seen++ == index) {
        img.width = frame->width;
        img.height = frame->height;
        img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
        sws = sws_getContext(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
                             frame->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
        sws_setColorspaceDetails(sws, sws_getCoefficients(SWS_CS_ITU709), 0, sws_getCoefficients(SWS_CS_DEFAULT), 1,
                                 0, 1 << 16, 1 << 16);
        std::uint8_t* dst[1] = {img.rgb.data()};
        const int dst_stride[1] = {3 * img.width};
        sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, dst_stride);
        return true;
      }
    }
  };
  bool got = false;
  if (dec != nullptr && avcodec_parameters_to_context(dec, par) >= 0 && avcodec_open2(dec, codec, nullptr) >= 0) {
    while (!got && av_read_frame(in.fmt, pkt) >= 0) {
      if (pkt->stream_index == s && avcodec_send_packet(dec, pkt) >= 0) got = take();
      av_packet_unref(pkt);
    }
    if (!got && avcodec_send_packet(dec, nullptr) >= 0) got = take();
  } else {
    error = "cannot open the decoder";
  }
  sws_freeContext(sws);
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  if (!error.empty()) throw RenderError(path.string() + ": " + error);
  if (!got)
    throw RenderError(path.string() + ": has " + std::to_string(seen) + " frames, no frame " + std::to_string(index));
  return img;
}

}  // namespace conav::render
