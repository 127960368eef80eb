#include "conav/core/log.hpp"

#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <utility>

namespace conav::log {
namespace {

std::mutex& sinkMutex() {
  static std::mutex m;
  return m;
}

Sink& currentSink() {
  static Sink sink;
  return sink;
}

void writeToStderr(std::string_view source, std::string_view text) {
  if (source.empty()) std::fprintf(stderr, "%.*s\n", static_cast<int>(text.size()), text.data());
  else
    std::fprintf(stderr, "%.*s: %.*s\n", static_cast<int>(source.size()), source.data(),
                 static_cast<int>(text.size()), text.data());
}

}  // namespace

Sink setSink(Sink sink) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  return std::exchange(currentSink(), std::move(sink));
}

void write(Level level, std::string_view source, std::string_view text) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  if (currentSink()) currentSink()(level, source, text);
  else writeToStderr(source, text);
}

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

}  // namespace conav::log
