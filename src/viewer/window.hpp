// The viewer's window: GLFW set-up and tear-down for the process (signals, GLFW's and MuJoCo's error
// handlers, a bounded shutdown) and one window with its OpenGL context, whose key, mouse, scroll and
// joystick callbacks go to an InputHandler.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

struct GLFWwindow;

namespace conav::viewer {

/// What the window's callbacks (and the input script) call.
class InputHandler {
 public:
  virtual ~InputHandler() = default;
  virtual void onKey(int key, int action, int mods) = 0;
  virtual void onMouseButton(int button, int action, int mods) = 0;
  virtual void onCursor(double x, double y) = 0;
  virtual void onScroll(double dy) = 0;
  virtual void onJoystick(int jid, int event) = 0;
};

/// Installs the SIGINT/SIGTERM handlers and GLFW's and MuJoCo's error handlers, then glfwInit; false (with
/// GLFW's reason in `error`) when there is no display.
bool initWindowSystem(std::string& error);
/// glfwTerminate.
void closeWindowSystem();
/// The stop signal received (SIGINT, SIGTERM), 0 for none.
int stopSignal();

class Window {
 public:
  Window() = default;
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  /// Opens the window (vsync on, no multisampling) and makes its context current; its callbacks go to
  /// `handler`. False (with `error`) when no window with an OpenGL context can be made.
  bool open(int width, int height, const std::string& title, InputHandler& handler, std::string& error);
  void setTitle(const std::string& title);
  /// The framebuffer's size in pixels (0 x 0 when minimised).
  void framebufferSize(int& width, int& height) const;
  /// The window's height in screen coordinates (for mouse drags), at least 1.
  int height() const;
  bool shouldClose() const;
  void requestClose();
  void swapBuffers();
  /// Handles the pending events (the callbacks run in here).
  static void pollEvents();

 private:
  GLFWwindow* window_ = nullptr;
};

/// Exits the process if shutdown hangs: quitting is bounded whatever a driver does.
class ShutdownWatchdog {
 public:
  explicit ShutdownWatchdog(double seconds);
  ~ShutdownWatchdog();  // not copyable (its mutex)

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace conav::viewer
