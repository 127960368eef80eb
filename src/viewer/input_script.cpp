#include "conav/viewer/input_script.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include "conav/io/csv.hpp"

namespace conav::viewer {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

int keyFromName(const std::string& raw) {
  const std::string n = upper(raw);
  if (n.size() == 1 && n[0] >= 'A' && n[0] <= 'Z') return GLFW_KEY_A + (n[0] - 'A');
  if (n.size() == 1 && n[0] >= '0' && n[0] <= '9') return GLFW_KEY_0 + (n[0] - '0');
  if (n.size() >= 2 && n[0] == 'F') {
    double f = 0;
    if (io::parseReal(n.substr(1), f) && f >= 1 && f <= 12) return GLFW_KEY_F1 + static_cast<int>(f) - 1;
  }
  static const std::pair<const char*, int> table[] = {
      {"UP", GLFW_KEY_UP}, {"DOWN", GLFW_KEY_DOWN}, {"LEFT", GLFW_KEY_LEFT}, {"RIGHT", GLFW_KEY_RIGHT},
      {"SPACE", GLFW_KEY_SPACE}, {"ESCAPE", GLFW_KEY_ESCAPE}, {"ESC", GLFW_KEY_ESCAPE}, {"ENTER", GLFW_KEY_ENTER},
      {"BACKSPACE", GLFW_KEY_BACKSPACE}, {"TAB", GLFW_KEY_TAB}, {"PERIOD", GLFW_KEY_PERIOD}, {".", GLFW_KEY_PERIOD},
      {"COMMA", GLFW_KEY_COMMA}, {"MINUS", GLFW_KEY_MINUS}, {"-", GLFW_KEY_MINUS}, {"EQUAL", GLFW_KEY_EQUAL},
      {"PLUS", GLFW_KEY_EQUAL}, {"+", GLFW_KEY_EQUAL}, {"LEFT_BRACKET", GLFW_KEY_LEFT_BRACKET},
      {"[", GLFW_KEY_LEFT_BRACKET}, {"RIGHT_BRACKET", GLFW_KEY_RIGHT_BRACKET}, {"]", GLFW_KEY_RIGHT_BRACKET},
      {"LEFT_SHIFT", GLFW_KEY_LEFT_SHIFT}};
  for (const auto& [name, key] : table)
    if (n == name) return key;
  return -1;
}

std::vector<ScriptEvent> parseInputScript(const std::string& text, const std::string& source) {
  std::vector<ScriptEvent> events;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    auto fail = [&](const std::string& why) -> ScriptError {
      return ScriptError(source + ":" + std::to_string(line_no) + ": " + why);
    };
    if (w.size() < 2) throw fail("expected 'TIME EVENT [ARGS]'");
    ScriptEvent e;
    e.line = line_no;
    std::string t = w[0];
    if (t[0] == 'f' || t[0] == 'F') {
      e.clock = ScriptEvent::Clock::Frame;
      t.erase(0, 1);
    } else if (t[0] == 'w' || t[0] == 'W') {
      e.clock = ScriptEvent::Clock::Wall;
      t.erase(0, 1);
    }
    if (!io::parseReal(t, e.at) || !(e.at >= 0.0) || e.at > 1e9)
      throw fail("time '" + w[0] + "' is not a non-negative number (seconds; f<N> frames; w<S> wall seconds)");
    const std::string ev = w[1];
    const std::size_t nargs = w.size() - 2;
    auto need = [&](std::size_t lo, std::size_t hi) {
      if (nargs < lo || nargs > hi) throw fail("'" + ev + "' takes " + std::to_string(lo) + (lo == hi ? "" : "-" + std::to_string(hi)) + " argument(s)");
    };
    auto coord = [&](const std::string& s) {
      double v = 0;
      if (!io::parseReal(s, v) || !std::isfinite(v)) throw fail("'" + s + "' is not a pixel coordinate");
      return v;
    };
    auto button = [&](const std::string& s) {
      const std::string b = upper(s);
      if (b == "LEFT") return GLFW_MOUSE_BUTTON_LEFT;
      if (b == "RIGHT") return GLFW_MOUSE_BUTTON_RIGHT;
      if (b == "MIDDLE") return GLFW_MOUSE_BUTTON_MIDDLE;
      throw fail("unknown mouse button '" + s + "' (left, right, middle)");
    };
    if (ev == "key" || ev == "key_down" || ev == "key_up") {
      need(1, 1);
      e.type = ev == "key" ? ScriptEvent::Type::Key
               : ev == "key_down" ? ScriptEvent::Type::KeyDown : ScriptEvent::Type::KeyUp;
      e.key = keyFromName(w[2]);
      if (e.key < 0) throw fail("unknown key '" + w[2] + "'");
    } else if (ev == "mouse_down") {
      need(2, 3);
      e.type = ScriptEvent::Type::MouseDown;
      std::size_t i = 2;
      if (nargs == 3) e.button = button(w[i++]);
      e.x = coord(w[i]);
      e.y = coord(w[i + 1]);
    } else if (ev == "mouse_move") {
      need(2, 2);
      e.type = ScriptEvent::Type::MouseMove;
      e.x = coord(w[2]);
      e.y = coord(w[3]);
    } else if (ev == "mouse_up") {
      need(0, 1);
      e.type = ScriptEvent::Type::MouseUp;
      if (nargs == 1) e.button = button(w[2]);
    } else if (ev == "scroll") {
      need(1, 1);
      e.type = ScriptEvent::Type::Scroll;
      e.y = coord(w[2]);
    } else if (ev == "close") {
      need(0, 0);
      e.type = ScriptEvent::Type::Close;
    } else {
      throw fail("unknown event '" + ev + "' (key, key_down, key_up, mouse_down, mouse_move, mouse_up, scroll, close)");
    }
    events.push_back(e);
  }
  return events;
}

std::vector<ScriptEvent> loadInputScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScriptError(path + ": cannot read the input script");
  std::ostringstream os;
  os << in.rdbuf();
  return parseInputScript(os.str(), path);
}

}  // namespace conav::viewer
