#include "window.hpp"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "conav/core/log.hpp"
#include "conav/viewer/viewer_app.hpp"

namespace conav::viewer {

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) { g_signal = sig; }

std::string g_glfw_error;
void onGlfwError(int /*code*/, const char* text) { g_glfw_error = text != nullptr ? text : "unknown GLFW error"; }

void onMujocoError(const char* text) {
  // MuJoCo's error handler must not return; a clear line and a non-zero exit instead of its exit(1).
  log::error("conav-view", std::string("MuJoCo error: ") + text);
  std::fflush(stderr);
  std::_Exit(kExitRuntime);
}
void onMujocoWarning(const char* text) { log::warning("conav-view", std::string("MuJoCo warning: ") + text); }

// GLFW's joystick callback has no user pointer: the handler of the open window.
InputHandler* g_joystick_handler = nullptr;

InputHandler& handlerOf(GLFWwindow* w) { return *static_cast<InputHandler*>(glfwGetWindowUserPointer(w)); }

}  // namespace

bool initWindowSystem(std::string& error) {
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  mju_user_error = onMujocoError;
  mju_user_warning = onMujocoWarning;
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_TRUE) return true;
  error = g_glfw_error;
  return false;
}

void closeWindowSystem() { glfwTerminate(); }

int stopSignal() { return static_cast<int>(g_signal); }

Window::~Window() {
  g_joystick_handler = nullptr;
  if (window_ != nullptr) glfwDestroyWindow(window_);
}

bool Window::open(int width, int height, const std::string& title, InputHandler& handler, std::string& error) {
  glfwWindowHint(GLFW_SAMPLES, 0);  // multisampling is slow on llvmpipe
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    error = "cannot create a window with an OpenGL context: " + g_glfw_error;
    return false;
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window_, &handler);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
    handlerOf(w).onKey(key, action, mods);
  });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    handlerOf(w).onMouseButton(button, action, mods);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { handlerOf(w).onCursor(x, y); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double /*dx*/, double dy) { handlerOf(w).onScroll(dy); });
  g_joystick_handler = &handler;
  glfwSetJoystickCallback([](int jid, int event) {
    if (g_joystick_handler != nullptr) g_joystick_handler->onJoystick(jid, event);
  });
  return true;
}

void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::framebufferSize(int& width, int& height) const {
  width = height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
}

int Window::height() const {
  int h = 1;
  glfwGetWindowSize(window_, nullptr, &h);
  return std::max(1, h);
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }
void Window::requestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::swapBuffers() { glfwSwapBuffers(window_); }
void Window::pollEvents() { glfwPollEvents(); }

ShutdownWatchdog::ShutdownWatchdog(double seconds) {
  thread_ = std::thread([this, seconds] {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; })) {
      log::error("conav-view", log::format("shutdown took longer than %.0f s; exiting", seconds));
      std::fflush(stderr);
      std::_Exit(kExitRuntime);
    }
  });
}

ShutdownWatchdog::~ShutdownWatchdog() {
  {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

}  // namespace conav::viewer
