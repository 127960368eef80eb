#include "conav/viewer/viewer_app.hpp"

#include <GLFW/glfw3.h>
#include <lodepng.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/render/overlays.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/mujoco_scene.hpp"
#include "conav/io/scenario.hpp"
#include "conav/viewer/input_script.hpp"
#include "conav/viewer/live_input.hpp"
#include "conav/viewer/session.hpp"
#include "widgets.hpp"

namespace fs = std::filesystem;

namespace conav::viewer {

namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// ---- process-wide hooks -------------------------------------------------------------

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) { g_signal = sig; }

std::string g_glfw_error;
void onGlfwError(int /*code*/, const char* text) { g_glfw_error = text != nullptr ? text : "unknown GLFW error"; }

void onMujocoError(const char* text) {
  // MuJoCo's error handler must not return; a clear line and a non-zero exit instead of its exit(1).
  std::fprintf(stderr, "conav-view: MuJoCo error: %s\n", text);
  std::fflush(stderr);
  std::_Exit(kExitRuntime);
}
void onMujocoWarning(const char* text) { std::fprintf(stderr, "conav-view: MuJoCo warning: %s\n", text); }

// ---- cameras, overlays ----------------------------------------------------------------

enum class Cam { Top, Chase, Stylus, Free };
const char* camName(Cam c) {
  switch (c) {
    case Cam::Top: return "top";
    case Cam::Chase: return "chase";
    case Cam::Stylus: return "stylus";
    case Cam::Free: return "free";
  }
  return "top";
}
Cam parseCam(const std::string& s) {
  for (Cam c : {Cam::Top, Cam::Chase, Cam::Stylus, Cam::Free})
    if (s == camName(c)) return c;
  throw std::invalid_argument("unknown camera '" + s + "' (expected one of: top, chase, stylus, free)");
}

struct Toggles {
  render::OverlayToggles r;
  bool stylus = true;
  bool status = true;
  bool help = false;
};

/// render::parseOverlayToggles' spec plus the viewer's own `stylus`, `status` and `help`.
Toggles parseToggles(const std::string& spec) {
  Toggles t;
  std::string rest;
  std::stringstream in(spec);
  for (std::string item; std::getline(in, item, ',');) {
    if (item == "stylus" || item == "-stylus") {
      t.stylus = item[0] != '-';
    } else if (item == "status" || item == "-status") {
      t.status = item[0] != '-';
    } else if (item == "help" || item == "-help") {
      t.help = item[0] != '-';
    } else {
      if (item == "none") t.stylus = t.status = false;
      if (item == "all") t.stylus = t.status = true;
      rest += (rest.empty() ? "" : ",") + item;
    }
  }
  if (!rest.empty()) t.r = render::parseOverlayToggles(rest);
  return t;
}

// ---- the scenarios ] and [ step through -----------------------------------------------

class ScenarioList {
 public:
  ScenarioList(const ViewerOptions& o, const core::Params& params) : params_(params) {
    if (o.scenario.empty()) {
      seeds_ = true;
      seed_ = o.seed;
    } else {
      planner_seed_ = static_cast<std::uint64_t>(o.seed >= 0 ? o.seed : 1);
      const fs::path file(o.scenario);
      files_.push_back(file);
      std::error_code ec;
      const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        const auto ext = e.path().extension();
        if ((ext == ".yaml" || ext == ".yml") && !fs::equivalent(e.path(), file, ec)) files_.push_back(e.path());
      }
      std::sort(files_.begin() + 1, files_.end());
      // Start at the given file, then the folder's others in name order after it.
      std::vector<fs::path> ordered{file};
      for (std::size_t i = 1; i < files_.size(); ++i)
        if (files_[i].filename() > file.filename()) ordered.push_back(files_[i]);
      for (std::size_t i = 1; i < files_.size(); ++i)
        if (files_[i].filename() < file.filename()) ordered.push_back(files_[i]);
      files_ = ordered;
    }
    current_ = loadCurrent();  // throws: bad input
  }

  const sim::Scenario& current() const { return current_; }
  std::uint64_t plannerSeed() const { return seeds_ ? static_cast<std::uint64_t>(seed_) : planner_seed_; }
  std::string stem() const { return seeds_ ? "seed" + std::to_string(seed_) : files_[index_].stem().string(); }
  std::string name() const { return seeds_ ? "random seed " + std::to_string(seed_) : files_[index_].string(); }

  /// Moves to the next (+1) or previous (−1) scenario; on a scenario that does not load, stays and says why.
  bool step(int dir, std::string& error) {
    const std::size_t old_index = index_;
    const std::int64_t old_seed = seed_;
    if (seeds_) {
      seed_ = std::max<std::int64_t>(0, seed_ + dir);
    } else {
      const auto n = static_cast<std::int64_t>(files_.size());
      index_ = static_cast<std::size_t>(((static_cast<std::int64_t>(index_) + dir) % n + n) % n);
    }
    try {
      current_ = loadCurrent();
      return true;
    } catch (const std::exception& e) {
      error = std::string("cannot load the next scenario: ") + e.what();
      index_ = old_index;
      seed_ = old_seed;
      return false;
    }
  }

 private:
  sim::Scenario loadCurrent() const {
    return seeds_ ? io::randomScenario(static_cast<std::uint64_t>(seed_), params_)
                  : io::loadScenario(files_[index_].string(), params_);
  }
  core::Params params_;
  bool seeds_ = false;
  std::int64_t seed_ = 0;
  std::uint64_t planner_seed_ = 1;
  std::vector<fs::path> files_;
  std::size_t index_ = 0;
  sim::Scenario current_;
};

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

fs::path uniquePath(const fs::path& base, const std::string& ext = "") {
  fs::path p = base.string() + ext;
  for (int i = 2; fs::exists(p); ++i) p = base.string() + "-" + std::to_string(i) + ext;
  return p;
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// ---- the window ------------------------------------------------------------------------

class Viewer {
 public:
  Viewer(const ViewerOptions& o, const core::Params& params, ScenarioList list, Toggles toggles, Cam cam,
         std::vector<ScriptEvent> script, SessionConfig session_config)
      : o_(o),
        params_(params),
        list_(std::move(list)),
        toggles_(toggles),
        cam_kind_(cam),
        script_(std::move(script)),
        session_(std::move(session_config)),
        mapping_(StylusMapping::fromModel(params)),
        mouse_(mapping_, o.mouse_travel_px),
        keys_(params.pilot),
        pad_(params),
        input_(session_.config().input) {
    mjv_defaultCamera(&cam_);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjr_defaultContext(&con_);
  }

  ~Viewer() {
    g_viewer = nullptr;
    session_.stop();
    freeScene();
    if (window_ != nullptr) glfwDestroyWindow(window_);
  }

  /// Opens the window and the OpenGL context; false (with `error`) when there is no display.
  bool open(std::string& error) {
    glfwWindowHint(GLFW_SAMPLES, 0);  // multisampling is slow on llvmpipe
    glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
    window_ = glfwCreateWindow(o_.width, o_.height, ("conav-view: " + list_.name()).c_str(), nullptr, nullptr);
    if (window_ == nullptr) {
      error = "cannot create a window with an OpenGL context: " + g_glfw_error;
      return false;
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onKey(key, action, mods);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onMouseButton(button, action, mods);
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onCursor(x, y);
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double /*dx*/, double dy) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onScroll(dy);
    });
    g_viewer = this;
    glfwSetJoystickCallback([](int jid, int event) {
      if (g_viewer != nullptr) g_viewer->onJoystick(jid, event);
    });
    buildScene(list_.current());
    return true;
  }

  /// Starts the session and runs the window until a quit request; returns the exit code.
  int run() {
    if (input_ == InputKind::Gamepad && findGamepad() < 0) {
      std::fprintf(stderr,
                   "conav-view: --input gamepad: no gamepad or joystick found (GLFW sees none); falling back to "
                   "the keyboard (arrows/WASD). Connect one and press I to switch.\n");
      input_ = InputKind::Keyboard;
      notice("no gamepad: keyboard input (arrows/WASD)");
    }
    SessionConfig c = session_.config();
    // One frame before the force loop starts: llvmpipe compiles its shaders on the first
    // frame (up to a second), and sim time should not run ahead of the window meanwhile.
    {
      frame_.plant.pose = list_.current().start;
      int w = 0, h = 0;
      glfwGetFramebufferSize(window_, &w, &h);
      if (w > 0 && h > 0) renderFrame(mjrRect{0, 0, w, h});
      glfwSwapBuffers(window_);
    }
    session_.setInput(input_);
    session_.load(list_.current(), list_.plannerSeed());
    if (!o_.record.empty()) session_.startRecording(o_.record);

    const auto t0 = Clock::now();
    bool last = false;
    int code = kExitOk;
    std::vector<double> render_s;
    render_s.reserve(1 << 16);
    while (!last) {
      const auto frame_start = Clock::now();
      glfwPollEvents();
      pollGamepad();
      dispatchScript(Seconds(frame_start - t0).count());
      if (g_signal != 0) {
        std::fprintf(stderr, "conav-view: %s: quitting\n", g_signal == SIGINT ? "SIGINT" : "SIGTERM");
        last = true;
      }
      if (quit_ || glfwWindowShouldClose(window_)) last = true;
      // --exit-after: enough sim time, or the episode ended and nothing scripted is left to restart it.
      if (o_.exit_after >= 0.0 &&
          (session_.sessionTime() >= o_.exit_after || (session_.ended() && next_event_ >= script_.size())))
        last = true;
      if (o_.exit_on_end && session_.ended()) last = true;
      session_.snapshot(frame_);
      if (first_frame_) {
        first_frame_ = false;
        frames_t0_ = Clock::now();
      }
      int w = 0, h = 0;
      glfwGetFramebufferSize(window_, &w, &h);
      const mjrRect vp{0, 0, w, h};
      if (w <= 0 || h <= 0) {  // minimised: nothing to draw
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      const auto r0 = Clock::now();
      renderFrame(vp);
      render_s.push_back(Seconds(Clock::now() - r0).count());
      if (last && !o_.screenshot.empty() && !saveScreenshot(o_.screenshot, vp)) code = kExitRuntime;
      if (shot_requested_) {
        shot_requested_ = false;
        saveScreenshot(uniquePath(fs::path("conav-view-" + timestamp()), ".png"), vp);
      }
      glfwSwapBuffers(window_);
      ++frames_;
      if (!last && o_.fps_cap > 0.0)  // swaps that do not block (Xvfb, vsync off) would spin
        std::this_thread::sleep_until(frame_start +
                                      std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / o_.fps_cap)));
    }
    const double frame_wall = Seconds(Clock::now() - frames_t0_).count();
    session_.stop();
    if (o_.bench) {
      const LoopStats s = session_.stats();
      std::vector<double> r = render_s;
      std::sort(r.begin(), r.end());
      const double median_ms = r.empty() ? 0.0 : 1e3 * r[r.size() / 2];
      int fw = 0, fh = 0;
      glfwGetFramebufferSize(window_, &fw, &fh);
      const double run_wall = std::max(1e-9, s.running_wall_s);
      std::printf(
          "conav-view bench: %dx%d, plant %s, input %s, %s planner, speed %g\n"
          "  sim rate        %.4f sim s per wall s (%.3f sim s in %.3f s running)\n"
          "  force loop      %.1f Hz (%llu ticks; tick lag p99 %.3f ms, max %.3f ms; %llu slips; %s)\n"
          "  frame rate      %.1f fps (%llu frames in %.2f s; render %.1f ms median)\n"
          "  plans           %llu (%.1f per sim s)\n",
          fw, fh, c.plant.c_str(), toString(input_), toString(c.schedule), c.speed, s.sim_s / run_wall, s.sim_s,
          run_wall, static_cast<double>(s.ticks) / run_wall, static_cast<unsigned long long>(s.ticks),
          1e3 * s.lag_p99_s, 1e3 * s.lag_max_s, static_cast<unsigned long long>(s.slips), s.scheduler.c_str(),
          static_cast<double>(frames_) / std::max(1e-9, frame_wall), static_cast<unsigned long long>(frames_),
          frame_wall, median_ms, static_cast<unsigned long long>(s.plans),
          s.sim_s > 0 ? static_cast<double>(s.plans) / s.sim_s : 0.0);
      std::fflush(stdout);
    }
    if (const auto sum = session_.lastSummary(); sum && o_.exit_on_end)
      std::fprintf(stderr, "conav-view: %s: %s after %.2f s, min obstacle distance %.3f m\n", list_.name().c_str(),
                   sim::toString(sum->outcome), sum->duration_s, sum->min_obstacle_distance);
    return code;
  }

  // ---- input handlers: GLFW callbacks and the input script ------------------------------

  void onKey(int key, int action, int /*mods*/) {
    if (action == GLFW_REPEAT) return;
    const bool press = action == GLFW_PRESS;
    if (input_ == InputKind::Keyboard && keys_.key(key, press)) {
      session_.setIntent(keys_.intent());
      return;
    }
    if (!press) return;
    switch (key) {
      case GLFW_KEY_ESCAPE: quit_ = true; break;
      case GLFW_KEY_SPACE: session_.setPaused(!session_.paused()); break;
      case GLFW_KEY_PERIOD:
        if (!session_.paused()) session_.setPaused(true);
        session_.stepOnce(1);
        break;
      case GLFW_KEY_BACKSPACE: session_.reset(); break;
      case GLFW_KEY_RIGHT_BRACKET: case GLFW_KEY_PAGE_DOWN: nextScenario(+1); break;
      case GLFW_KEY_LEFT_BRACKET: case GLFW_KEY_PAGE_UP: nextScenario(-1); break;
      case GLFW_KEY_G: {
        const core::GuidanceMode m = frame_.mode == core::GuidanceMode::Proposed ? core::GuidanceMode::CollisionOnly
                                     : frame_.mode == core::GuidanceMode::CollisionOnly ? core::GuidanceMode::None
                                                                                        : core::GuidanceMode::Proposed;
        session_.setMode(m);
        frame_.mode = m;
        break;
      }
      case GLFW_KEY_I: cycleInput(); break;
      case GLFW_KEY_C:
        cam_kind_ = static_cast<Cam>((static_cast<int>(cam_kind_) + 1) % 4);
        applyCamera();
        break;
      case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: changeSpeed(2.0); break;
      case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: changeSpeed(0.5); break;
      case GLFW_KEY_R: toggleRecording(); break;
      case GLFW_KEY_1: toggles_.r.path = !toggles_.r.path; break;
      case GLFW_KEY_2: toggles_.r.goals = !toggles_.r.goals; break;
      case GLFW_KEY_3: toggles_.r.forces = !toggles_.r.forces; break;
      case GLFW_KEY_4: toggles_.r.detection_radius = !toggles_.r.detection_radius; break;
      case GLFW_KEY_5: toggles_.r.trajectory = !toggles_.r.trajectory; break;
      case GLFW_KEY_6: toggles_.r.markers = !toggles_.r.markers; break;
      case GLFW_KEY_7: toggles_.r.hud = !toggles_.r.hud; break;
      case GLFW_KEY_8: toggles_.r.force_plot = !toggles_.r.force_plot; break;
      case GLFW_KEY_9: toggles_.stylus = !toggles_.stylus; break;
      case GLFW_KEY_0: toggles_.status = !toggles_.status; break;
      case GLFW_KEY_H: case GLFW_KEY_F1: toggles_.help = !toggles_.help; break;
      case GLFW_KEY_F12: shot_requested_ = true; break;
      default: break;
    }
  }

  void onMouseButton(int button, int action, int /*mods*/) {
    const bool press = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) {
      left_ = press;
      if (input_ == InputKind::Mouse) {
        if (press) mouse_.press(cursor_x_, cursor_y_);
        else mouse_.release();
        session_.setIntent(mouse_.intent());
      }
    } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      right_ = press;
    } else if (button == GLFW_MOUSE_BUTTON_MIDDLE) {
      middle_ = press;
    }
  }

  void onCursor(double x, double y) {
    const double dx = x - cursor_x_, dy = y - cursor_y_;
    cursor_x_ = x;
    cursor_y_ = y;
    if (left_ && input_ == InputKind::Mouse) {
      mouse_.move(x, y);
      session_.setIntent(mouse_.intent());
    }
    if ((right_ || middle_) && cam_kind_ == Cam::Free && display_) {
      int h = 1;
      glfwGetWindowSize(window_, nullptr, &h);
      mjv_moveCamera(display_->model(), right_ ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V, dx / std::max(1, h),
                     dy / std::max(1, h), &scn_, &cam_);
    }
  }

  void onScroll(double dy) {
    if (cam_kind_ == Cam::Free && display_) mjv_moveCamera(display_->model(), mjMOUSE_ZOOM, 0.0, -0.05 * dy, &scn_, &cam_);
  }

  void onJoystick(int jid, int event) {
    if (event == GLFW_CONNECTED) {
      notice(std::string("gamepad connected: ") + (glfwGetJoystickName(jid) ? glfwGetJoystickName(jid) : "?"));
    } else if (event == GLFW_DISCONNECTED && jid == joystick_) {
      joystick_ = -1;
      if (input_ == InputKind::Gamepad) {
        notice("gamepad disconnected: keyboard input (arrows/WASD)");
        setInput(InputKind::Keyboard);
      }
    }
  }

 private:
  static inline Viewer* g_viewer = nullptr;

  void notice(const std::string& text) {
    ui_message_ = text;
    std::fprintf(stderr, "conav-view: %s\n", text.c_str());
  }

  int findGamepad() {
    for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid)
      if (glfwJoystickPresent(jid) == GLFW_TRUE) return joystick_ = jid;
    return joystick_ = -1;
  }

  void pollGamepad() {
    if (input_ != InputKind::Gamepad || joystick_ < 0) return;
    float ax = 0.0f, ay = 0.0f;
    GLFWgamepadstate state;
    if (glfwJoystickIsGamepad(joystick_) == GLFW_TRUE && glfwGetGamepadState(joystick_, &state) == GLFW_TRUE) {
      ax = state.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
      ay = state.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
    } else {
      int n = 0;
      const float* axes = glfwGetJoystickAxes(joystick_, &n);
      if (axes != nullptr && n >= 2) {
        ax = axes[0];
        ay = axes[1];
      }
    }
    session_.setIntent(pad_.intentOf(ax, ay));
  }

  void setInput(InputKind k) {
    keys_.releaseAll();
    mouse_.release();
    session_.setIntent({});
    input_ = k;
    session_.setInput(k);
  }

  void cycleInput() {
    InputKind k = static_cast<InputKind>((static_cast<int>(input_) + 1) % 4);
    if (k == InputKind::Gamepad && findGamepad() < 0) {
      notice("no gamepad found: skipping gamepad input");
      k = InputKind::Pilot;
    }
    setInput(k);
    notice(std::string("input: ") + toString(k));
  }

  void changeSpeed(double factor) {
    speed_ = std::clamp(speed_ * factor, 1.0 / 16.0, 16.0);
    session_.setSpeed(speed_);
  }

  void toggleRecording() {
    // A fresh folder per recording, also for several within one second (not created yet when named).
    const fs::path base = fs::path(o_.record_dir) / (list_.stem() + "-" + timestamp());
    fs::path dir = uniquePath(base);
    for (int i = 2; std::find(issued_.begin(), issued_.end(), dir) != issued_.end(); ++i)
      dir = uniquePath(base.string() + "-" + std::to_string(i));
    issued_.push_back(dir);
    session_.toggleRecording(dir);
  }

  void nextScenario(int dir) {
    std::string error;
    if (!list_.step(dir, error)) {
      notice(error);
      return;
    }
    // The display first (MuJoCo's GL resources take a while on llvmpipe), then the force loop,
    // so that sim time does not run ahead of the window.
    try {
      buildScene(list_.current());
      session_.load(list_.current(), list_.plannerSeed());
    } catch (const std::exception& e) {
      notice(std::string("cannot load ") + list_.name() + ": " + e.what());
      list_.step(-dir, error);
      buildScene(list_.current());
      session_.load(list_.current(), list_.plannerSeed());
    }
    glfwSetWindowTitle(window_, ("conav-view: " + list_.name()).c_str());
    notice("scenario: " + list_.name());
  }

  void freeScene() {
    if (!gl_ready_) return;
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    gl_ready_ = false;
  }

  void buildScene(const sim::Scenario& sc) {
    freeScene();
    display_ = std::make_unique<sim::MujocoScene>(sc, params_);
    const mjModel* m = display_->model();
    mjv_defaultScene(&scn_);
    mjv_makeScene(m, &scn_, m->ngeom + render::Overlays::maxGeoms() + 500);
    mjr_defaultContext(&con_);
    mjr_makeContext(m, &con_, mjFONTSCALE_100);
    gl_ready_ = true;
    stylus_x_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "stylus_x")];
    stylus_y_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "stylus_y")];
    mjv_defaultFreeCamera(m, &free_cam_);
    free_cam_.elevation = -50.0;
    free_cam_.azimuth = 90.0;
    free_cam_.distance = 0.9 * m->stat.extent;
    const double cx = 0.5 * ((sc.arena ? sc.arena->xmin : -3.0) + (sc.arena ? sc.arena->xmax : 3.0));
    const double cy = 0.5 * ((sc.arena ? sc.arena->ymin : -3.0) + (sc.arena ? sc.arena->ymax : 3.0));
    free_cam_.lookat[0] = cx;
    free_cam_.lookat[1] = cy;
    free_cam_.lookat[2] = 0.0;
    ostate_ = render::OverlayState{};
    ostate_.start = sc.start;
    ostate_.goal = sc.goal;
    ostate_.pose = sc.start;
    ostate_.stop_distance = params_.pilot.stop_distance;
    ostate_.detection_radius = params_.guidance.detection_radius;
    ostate_.robot_radius = params_.robot.radius;
    ostate_.angular_gain = params_.guidance.angular_gain;
    path_version_ = static_cast<std::uint64_t>(-1);
    applyCamera();
  }

  void applyCamera() {
    if (!display_) return;
    const mjModel* m = display_->model();
    const char* fixed = cam_kind_ == Cam::Top ? "top" : cam_kind_ == Cam::Chase ? "jetbot_chase" : "stylus_view";
    const int id = cam_kind_ == Cam::Free ? -1 : mj_name2id(m, mjOBJ_CAMERA, fixed);
    if (id >= 0) {
      cam_.type = mjCAMERA_FIXED;
      cam_.fixedcamid = id;
    } else {
      cam_ = free_cam_;
      cam_.type = mjCAMERA_FREE;
      cam_kind_ = Cam::Free;
    }
  }

  /// The hand's and the stylus tip's travel: the hand at the intent q̇_u, the tip
  /// where the device pushed it (the command q̇_u + f), clipped to the travel.
  void stylusTravel(double& hx, double& hy, double& sx, double& sy) const {
    if (input_ == InputKind::Mouse) {
      hx = mouse_.travelX();
      hy = mouse_.travelY();
    } else {
      mapping_.travelOf(frame_.user, hx, hy);
    }
    mapping_.travelOf(frame_.command, sx, sy);
    sx = std::clamp(sx, -mapping_.range_x, mapping_.range_x);
    sy = std::clamp(sy, -mapping_.range_y, mapping_.range_y);
  }

  void poseDisplay() {
    const mjModel* m = display_->model();
    mjData* d = display_->data();
    if (!frame_.qpos.empty() && static_cast<int>(frame_.qpos.size()) == m->nq) {
      std::copy(frame_.qpos.begin(), frame_.qpos.end(), d->qpos);
    } else {
      const core::Pose2& p = frame_.plant.pose;
      mjtNum* q = d->qpos + display_->robotQposAddress();
      q[0] = p.x;
      q[1] = p.y;
      q[2] = display_->jetbot().wheel_radius;
      q[3] = std::cos(0.5 * p.theta);
      q[4] = q[5] = 0.0;
      q[6] = std::sin(0.5 * p.theta);
    }
    double hx = 0, hy = 0, sx = 0, sy = 0;
    stylusTravel(hx, hy, sx, sy);
    d->qpos[stylus_x_] = sx;
    d->qpos[stylus_y_] = sy;
    mj_forward(m, d);
  }

  void fillOverlayState() {
    render::OverlayState& s = ostate_;
    const core::GuidanceOutput& g = frame_.guidance;
    s.t = frame_.t;
    s.step = frame_.step;
    s.pose = frame_.plant.pose;
    s.command = frame_.command;
    s.fc_world = g.fc_world;
    s.fo_world = g.fo_world;
    s.f_world = g.f_world;
    s.f_norm = g.f.norm();
    s.lambda_o = g.lambda_o;
    s.lambda_p = g.lambda_p;
    s.guidance_goal = g.goal.goal;
    s.has_path = g.has_path;
    s.path_length = g.path_remaining;
    if (path_version_ != frame_.path_version) {
      s.path = frame_.path;
      path_version_ = frame_.path_version;
    }
    s.has_plan = frame_.has_plan;
    s.plan_status = frame_.plan_status;
    s.predicted_goal = g.goal.predicted;
    s.extended_goal = g.goal.goal;
    s.extensions = g.goal.extensions;
    s.plans = frame_.plans;
    s.plan_failures = frame_.plan_failures;
    s.trajectory = frame_.trajectory;
    s.plot_t = frame_.plot_t;
    s.plot_f = frame_.plot_f;
    s.caption.clear();
  }

  void renderFrame(const mjrRect& vp) {
    const mjModel* m = display_->model();
    poseDisplay();
    // The stylus lives in geom group 3 (hidden by default), with the Jetbot's collision tyres,
    // which are dropped again (as the off-screen renderer does).
    const bool stylus_cam = cam_kind_ == Cam::Stylus;
    opt_.geomgroup[3] = stylus_cam ? 1 : 0;
    mjv_updateScene(m, display_->data(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    if (stylus_cam) {
      int keep = 0;
      for (int i = 0; i < scn_.ngeom; ++i) {
        const mjvGeom& g = scn_.geoms[i];
        const bool robot_hidden = g.objtype == mjOBJ_GEOM && g.objid >= 0 && m->geom_group[g.objid] == 3 &&
                                  display_->isRobotGeom(g.objid);
        if (!robot_hidden) scn_.geoms[keep++] = g;
      }
      scn_.ngeom = keep;
      addDeviceForceArrow();
    }
    fillOverlayState();
    render::OverlayToggles on = toggles_.r;
    if (toggles_.help) on.hud = false;  // the help takes the HUD's corner
    overlays_.addGeoms(ostate_, on, vp.height, &scn_);
    mjr_render(vp, &scn_, &con_);
    overlays_.drawHud(ostate_, on, vp, &con_);
    if (toggles_.help) drawHelp(vp, &con_);
    if (toggles_.stylus) {
      double hx = 0, hy = 0, sx = 0, sy = 0;
      stylusTravel(hx, hy, sx, sy);
      const int side = std::clamp(vp.height / 4, 90, 220);
      const int legend = con_.charHeight + 12;
      drawStylusWidget(mjrRect{vp.left + 4, vp.bottom + legend, side, side + con_.charHeight + 4}, mapping_, hx, hy,
                       sx, sy, &con_);
    }
    if (toggles_.status) drawStatusBox(vp);
  }

  /// The force the device renders on the stylus tip (F = force_scale · f / limit, clipped to the
  /// Touch's 3.3 N), 4 cm per newton, for the stylus camera.
  void addDeviceForceArrow() {
    const core::StylusParams& sp = params_.stylus;
    const core::ForceCommand& f = frame_.guidance.f;
    const double fx = std::clamp(sp.force_scale * f.v / sp.v_at_limit, -3.3, 3.3);
    const double fy = std::clamp(sp.force_scale * f.w / sp.w_at_limit, -3.3, 3.3);
    const int tip = mj_name2id(display_->model(), mjOBJ_BODY, "stylus_tip");
    if (tip < 0 || !(std::hypot(fx, fy) > 0.05) || scn_.ngeom >= scn_.maxgeom) return;
    mjvGeom* g = scn_.geoms + scn_.ngeom++;
    const float rgba[4] = {0.95f, 0.55f, 0.1f, 1.0f};
    mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
    g->category = mjCAT_DECOR;
    g->emission = 0.35f;
    const mjtNum* p = display_->data()->xpos + 3 * tip;
    // MuJoCo 2.2.2 draws an arrow half as long as its connector: 2 cm per newton drawn as 4.
    mjv_makeConnector(g, mjGEOM_ARROW, 0.004, p[0], p[1], p[2] + 0.02, p[0] + 0.04 * fx, p[1] + 0.04 * fy,
                      p[2] + 0.02);
  }

  void drawStatusBox(const mjrRect& vp) {
    const LoopStats& st = frame_.stats;
    const double fps_wall = Seconds(Clock::now() - frames_t0_).count();
    std::string state = frame_.ended ? std::string("ended: ") + sim::toString(frame_.outcome)
                        : frame_.paused ? "paused" : "running";
    if (frame_.recording) state += "  [REC]";
    std::string labels = "scenario\ninput\nguidance\nrate\nstate";
    std::string values = list_.stem() + "\n" + toString(frame_.input) + "\n" + conditionName(frame_.mode) + "\n" +
                         format("x%g: %.2fx, %.0f Hz", frame_.speed, st.sim_rate, st.loop_hz) +
                         format(", %.0f fps", fps_wall > 0 ? static_cast<double>(frames_) / fps_wall : 0.0) + "\n" +
                         state;
    // The newest notice: the session's (recordings, episode ends) or the window's.
    if (frame_.message_id != seen_message_id_) {
      seen_message_id_ = frame_.message_id;
      if (!frame_.message.empty()) ui_message_ = frame_.message;
    }
    if (!ui_message_.empty()) {
      labels += "\nnote";
      values += "\n" + (ui_message_.size() > 48 ? ui_message_.substr(0, 45) + "..." : ui_message_);
    }
    labels += "\n ";
    values += std::string("\nH: help, C: camera (") + camName(cam_kind_) + ")";
    drawStatus(vp, labels, values, &con_);
  }

  bool saveScreenshot(const fs::path& path, const mjrRect& vp) {
    std::vector<unsigned char> rgb(static_cast<std::size_t>(vp.width) * static_cast<std::size_t>(vp.height) * 3);
    mjr_readPixels(rgb.data(), nullptr, vp, &con_);
    const std::size_t row = static_cast<std::size_t>(vp.width) * 3;
    std::vector<unsigned char> top_down(rgb.size());
    for (int y = 0; y < vp.height; ++y)
      std::memcpy(top_down.data() + static_cast<std::size_t>(y) * row,
                  rgb.data() + static_cast<std::size_t>(vp.height - 1 - y) * row, row);
    const unsigned err = lodepng_encode24_file(path.c_str(), top_down.data(), static_cast<unsigned>(vp.width),
                                               static_cast<unsigned>(vp.height));
    if (err != 0) {
      notice("cannot write screenshot '" + path.string() + "': " + lodepng_error_text(err));
      return false;
    }
    notice("screenshot " + path.string());
    return true;
  }

  void dispatchScript(double wall) {
    while (next_event_ < script_.size()) {
      const ScriptEvent& e = script_[next_event_];
      const bool due = e.clock == ScriptEvent::Clock::Sim     ? session_.sessionTime() + 1e-9 >= e.at
                       : e.clock == ScriptEvent::Clock::Frame ? static_cast<double>(frames_) >= e.at
                                                              : wall >= e.at;
      if (!due) return;
      ++next_event_;
      switch (e.type) {
        case ScriptEvent::Type::Key:
          onKey(e.key, GLFW_PRESS, 0);
          onKey(e.key, GLFW_RELEASE, 0);
          break;
        case ScriptEvent::Type::KeyDown: onKey(e.key, GLFW_PRESS, 0); break;
        case ScriptEvent::Type::KeyUp: onKey(e.key, GLFW_RELEASE, 0); break;
        case ScriptEvent::Type::MouseDown:
          onCursor(e.x, e.y);
          onMouseButton(e.button, GLFW_PRESS, 0);
          break;
        case ScriptEvent::Type::MouseMove: onCursor(e.x, e.y); break;
        case ScriptEvent::Type::MouseUp: onMouseButton(e.button, GLFW_RELEASE, 0); break;
        case ScriptEvent::Type::Scroll: onScroll(e.y); break;
        case ScriptEvent::Type::Close: glfwSetWindowShouldClose(window_, GLFW_TRUE); break;
      }
    }
  }

  const ViewerOptions& o_;
  core::Params params_;
  ScenarioList list_;
  Toggles toggles_;
  Cam cam_kind_;
  std::vector<ScriptEvent> script_;
  std::size_t next_event_ = 0;
  Session session_;
  StylusMapping mapping_;
  MouseStylus mouse_;
  KeyboardDrive keys_;
  GamepadDrive pad_;
  InputKind input_;
  int joystick_ = -1;
  double speed_ = session_.config().speed;

  GLFWwindow* window_ = nullptr;
  std::unique_ptr<sim::MujocoScene> display_;
  int stylus_x_ = 0, stylus_y_ = 0;
  mjvCamera cam_{}, free_cam_{};
  mjvOption opt_{};
  mjvScene scn_{};
  mjrContext con_{};
  bool gl_ready_ = false;
  render::Overlays overlays_;
  render::OverlayState ostate_;
  std::uint64_t path_version_ = static_cast<std::uint64_t>(-1);
  FrameState frame_;

  double cursor_x_ = 0.0, cursor_y_ = 0.0;
  bool left_ = false, right_ = false, middle_ = false;
  bool quit_ = false, shot_requested_ = false, first_frame_ = true;
  std::uint64_t frames_ = 0;
  Clock::time_point frames_t0_ = Clock::now();
  std::string ui_message_;
  std::uint64_t seen_message_id_ = 0;
  std::vector<fs::path> issued_;  // recording folders named so far
};

/// Exits the process if shutdown hangs: quitting is bounded whatever a driver does.
class ShutdownWatchdog {
 public:
  explicit ShutdownWatchdog(double seconds) {
    thread_ = std::thread([this, seconds] {
      std::unique_lock<std::mutex> lock(m_);
      if (!cv_.wait_for(lock, Seconds(seconds), [this] { return done_; })) {
        std::fprintf(stderr, "conav-view: shutdown took longer than %.0f s; exiting\n", seconds);
        std::fflush(stderr);
        std::_Exit(kExitRuntime);
      }
    });
  }
  ~ShutdownWatchdog() {
    {
      std::lock_guard<std::mutex> lock(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace

int runViewer(const ViewerOptions& o) {
  // 1. Everything that can be wrong with the input, before any window opens.
  core::Params params;
  std::unique_ptr<ScenarioList> list;
  SessionConfig sc;
  Toggles toggles;
  Cam cam = Cam::Top;
  std::vector<ScriptEvent> script;
  try {
    if (o.scenario.empty() && o.seed < 0)
      throw std::invalid_argument("give a scenario: --scenario FILE, or --seed N for a random one");
    params = config::loadParams(o.config);
    if (!o.sets.empty()) config::applyOverrides(params, o.sets);  // validated like the file
    list = std::make_unique<ScenarioList>(o, params);
    sc.params = params;
    sc.plant = o.plant;
    sc.planner = o.planner;
    sc.mode = sim::parseCondition(o.condition);
    sc.input = parseInputKind(o.input);
    sc.schedule = parseSchedule(o.schedule);
    sc.speed = o.speed;
    sc.timeout = o.timeout;
    sc.paused = o.paused;
    sc.rt_priority = o.rt_priority;
    if (o.rt_priority < 0 || o.rt_priority > 99) throw std::invalid_argument("--rt-priority must be in [0, 99]");
    if (std::find(sim::plantNames().begin(), sim::plantNames().end(), o.plant) == sim::plantNames().end())
      throw std::invalid_argument("unknown plant '" + o.plant + "' (expected kinematic or mujoco)");
    if (std::find(sim::plannerNames().begin(), sim::plannerNames().end(), o.planner) == sim::plannerNames().end())
      throw std::invalid_argument("unknown planner '" + o.planner + "' (expected nh-rrt, rs-rrt or direct)");
    if (!(o.speed > 0.0) || o.speed > 16.0) throw std::invalid_argument("--speed must be in (0, 16]");
    if (o.width < 64 || o.height < 64 || o.width > 7680 || o.height > 4320)
      throw std::invalid_argument("--width/--height must be in [64, 7680] x [64, 4320]");
    toggles = parseToggles(o.overlays);
    cam = parseCam(o.camera);
    if (!o.input_script.empty()) script = loadInputScript(o.input_script);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-view: %s\n", e.what());
    return kExitBadInput;
  }

  // 2. A display.
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  mju_user_error = onMujocoError;
  mju_user_warning = onMujocoWarning;
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() != GLFW_TRUE) {
    std::fprintf(stderr,
                 "conav-view: cannot open a window: %s\n"
                 "conav-view needs an X display: run it on a desktop session, or under a virtual one "
                 "(xvfb-run -a -s \"-screen 0 1280x1024x24\" conav-view ...)\n",
                 g_glfw_error.c_str());
    return kExitNoDisplay;
  }
  int code = kExitOk;
  {
    std::unique_ptr<Viewer> viewer;
    try {
      viewer = std::make_unique<Viewer>(o, params, std::move(*list), toggles, cam, std::move(script), sc);
      std::string error;
      if (!viewer->open(error)) {
        std::fprintf(stderr, "conav-view: %s\n", error.c_str());
        code = kExitNoDisplay;
      } else {
        code = viewer->run();
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-view: %s\n", e.what());
      code = kExitRuntime;
    }
    ShutdownWatchdog watchdog(5.0);
    viewer.reset();
    glfwTerminate();
  }
  return code;
}

}  // namespace conav::viewer
