#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <string>

#include "conav/viewer/input_script.hpp"

using namespace conav::viewer;

TEST(InputScript, ParsesEveryEventAndClock) {
  const auto ev = parseInputScript(
      "# a demo\n"
      "0.5 key_down up   # drive\n"
      "\n"
      "1 key_up UP\n"
      "f30 key space\n"
      "w2.5 mouse_down 320 240\n"
      "3 mouse_down right 10 20\n"
      "3.1 mouse_move 320.5 140\n"
      "4 mouse_up\n"
      "4 mouse_up right\n"
      "5 scroll -2\n"
      "6 key ]\n"
      "6 key F12\n"
      "7 close\n",
      "demo.txt");
  ASSERT_EQ(ev.size(), 12u);
  EXPECT_EQ(ev[0].clock, ScriptEvent::Clock::Sim);
  EXPECT_DOUBLE_EQ(ev[0].at, 0.5);
  EXPECT_EQ(ev[0].type, ScriptEvent::Type::KeyDown);
  EXPECT_EQ(ev[0].key, GLFW_KEY_UP);
  EXPECT_EQ(ev[0].line, 2);
  EXPECT_EQ(ev[1].type, ScriptEvent::Type::KeyUp);
  EXPECT_EQ(ev[2].clock, ScriptEvent::Clock::Frame);
  EXPECT_DOUBLE_EQ(ev[2].at, 30.0);
  EXPECT_EQ(ev[2].key, GLFW_KEY_SPACE);
  EXPECT_EQ(ev[3].clock, ScriptEvent::Clock::Wall);
  EXPECT_EQ(ev[3].type, ScriptEvent::Type::MouseDown);
  EXPECT_EQ(ev[3].button, GLFW_MOUSE_BUTTON_LEFT);
  EXPECT_DOUBLE_EQ(ev[3].x, 320.0);
  EXPECT_EQ(ev[4].button, GLFW_MOUSE_BUTTON_RIGHT);
  EXPECT_DOUBLE_EQ(ev[4].y, 20.0);
  EXPECT_EQ(ev[5].type, ScriptEvent::Type::MouseMove);
  EXPECT_DOUBLE_EQ(ev[5].x, 320.5);
  EXPECT_EQ(ev[7].button, GLFW_MOUSE_BUTTON_RIGHT);
  EXPECT_EQ(ev[8].type, ScriptEvent::Type::Scroll);
  EXPECT_DOUBLE_EQ(ev[8].y, -2.0);
  EXPECT_EQ(ev[9].key, GLFW_KEY_RIGHT_BRACKET);
  EXPECT_EQ(ev[10].key, GLFW_KEY_F12);
  EXPECT_EQ(ev[11].type, ScriptEvent::Type::Close);
}

TEST(InputScript, KeyNames) {
  EXPECT_EQ(keyFromName("w"), GLFW_KEY_W);
  EXPECT_EQ(keyFromName("7"), GLFW_KEY_7);
  EXPECT_EQ(keyFromName("Escape"), GLFW_KEY_ESCAPE);
  EXPECT_EQ(keyFromName("."), GLFW_KEY_PERIOD);
  EXPECT_EQ(keyFromName("backspace"), GLFW_KEY_BACKSPACE);
  EXPECT_EQ(keyFromName("F1"), GLFW_KEY_F1);
  EXPECT_EQ(keyFromName("F13"), -1);
  EXPECT_EQ(keyFromName("nokey"), -1);
}

TEST(InputScript, ErrorsNameTheFileTheLineAndTheProblem) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"0.5 jump\n", "demo:1: unknown event 'jump'"},
      {"\n-1 key UP\n", "demo:2: time '-1'"},
      {"abc key UP\n", "time 'abc'"},
      {"1 key NOPE\n", "unknown key 'NOPE'"},
      {"1 key\n", "'key' takes 1 argument"},
      {"1 mouse_down 10\n", "'mouse_down' takes 2-3"},
      {"1 mouse_down thumb 1 2\n", "unknown mouse button 'thumb'"},
      {"1 mouse_move x 2\n", "'x' is not a pixel coordinate"},
      {"1\n", "expected 'TIME EVENT [ARGS]'"},
      {"1 close now\n", "'close' takes 0"},
  };
  for (const auto& c : cases) {
    try {
      parseInputScript(c.text, "demo");
      ADD_FAILURE() << c.text;
    } catch (const ScriptError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(loadInputScript("/nonexistent/script.txt"), ScriptError);
}
