#pragma once
// The one place conav's libraries report to: a message with a level and the program or part that speaks
// ("conav-ros", "conav-view"), handed to a sink. The default sink writes "source: text" to standard error;
// a program or a test installs its own (to a file, a GUI line, or a vector to assert on).

#include <functional>
#include <string>
#include <string_view>

namespace conav::log {

enum class Level { debug, info, warning, error };

/// Receives every message; called from any thread (the library serialises the calls).
using Sink = std::function<void(Level level, std::string_view source, std::string_view text)>;

/// Installs `sink` for every later message and returns the previous one; an empty sink restores the default.
Sink setSink(Sink sink);

/// Hands one message to the sink.
void write(Level level, std::string_view source, std::string_view text);

/// printf-style formatting for the messages (a std::string, never truncated).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

inline void info(std::string_view source, std::string_view text) { write(Level::info, source, text); }
inline void warning(std::string_view source, std::string_view text) { write(Level::warning, source, text); }
inline void error(std::string_view source, std::string_view text) { write(Level::error, source, text); }

/// Installs a sink for the lifetime of the guard and restores the previous one after it (tests).
class ScopedSink {
 public:
  explicit ScopedSink(Sink sink) : previous_(setSink(std::move(sink))) {}
  ~ScopedSink() { setSink(std::move(previous_)); }
  ScopedSink(const ScopedSink&) = delete;
  ScopedSink& operator=(const ScopedSink&) = delete;

 private:
  Sink previous_;
};

}  // namespace conav::log
