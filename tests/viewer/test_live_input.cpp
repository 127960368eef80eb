// The input devices behind the Operator seam: each forms the intent q̇_u, the
// LiveOperator returns q̇_u + f (eq. 9). No window needed.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/viewer/live_input.hpp"

using namespace conav;
using viewer::InputKind;

namespace {

core::Params paper() { return config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml"); }

}  // namespace

TEST(InputKind, NamesRoundTripAndUnknownNamesAreRejected) {
  for (const auto& n : viewer::inputNames()) EXPECT_EQ(n, viewer::toString(viewer::parseInputKind(n)));
  try {
    viewer::parseInputKind("joystick");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'joystick'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gamepad"), std::string::npos);
  }
}

TEST(StylusMapping, ReadsTheTravelFromTheModelAndMapsBothWays) {
  const auto p = paper();
  const auto m = viewer::StylusMapping::fromModel(p);
  EXPECT_NEAR(m.range_x, 0.08, 1e-9);  // models/stylus.xml: ±80 mm
  EXPECT_NEAR(m.range_y, 0.08, 1e-9);
  const core::Twist full = m.commandOf(m.range_x, m.range_y);
  EXPECT_DOUBLE_EQ(full.v, p.stylus.v_at_limit);
  EXPECT_DOUBLE_EQ(full.w, p.stylus.w_at_limit);
  double x = 0, y = 0;
  m.travelOf({0.5, -2.0}, x, y);
  const core::Twist back = m.commandOf(x, y);
  EXPECT_NEAR(back.v, 0.5, 1e-12);
  EXPECT_NEAR(back.w, -2.0, 1e-12);
}

TEST(LiveOperator, CommandIsTheNewestIntentPlusTheFeltForce) {
  viewer::LiveOperator op;
  op.setName("keyboard");
  EXPECT_STREQ(op.name(), "keyboard");
  core::OperatorInput in;
  in.force = {0.25, -0.5};
  auto out = op.act(in);
  EXPECT_DOUBLE_EQ(out.user.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.v, 0.25);  // hands off: the device pushes the stylus by f
  op.setIntent({1.0, 0.5});
  op.setIntent({1.0, 2.0});  // the newest wins
  out = op.act(in);
  EXPECT_DOUBLE_EQ(out.user.v, 1.0);
  EXPECT_DOUBLE_EQ(out.user.w, 2.0);
  EXPECT_DOUBLE_EQ(out.command.v, 1.25);
  EXPECT_DOUBLE_EQ(out.command.w, 1.5);
  op.reset({}, {});  // the hand stays where it is
  EXPECT_DOUBLE_EQ(op.act(in).user.w, 2.0);
  in.force = {std::nan(""), 1.0};  // a non-finite force is not passed on
  out = op.act(in);
  EXPECT_DOUBLE_EQ(out.command.v, 1.0);
  EXPECT_DOUBLE_EQ(out.command.w, 3.0);
}

TEST(MouseStylus, DragUpIsForwardDragLeftIsTurnLeftReleaseCentres) {
  const auto p = paper();
  viewer::MouseStylus mouse(viewer::StylusMapping::fromModel(p), 150.0);
  EXPECT_FALSE(mouse.held());
  mouse.move(0, 0);  // no button: nothing
  EXPECT_DOUBLE_EQ(mouse.intent().v, 0.0);
  mouse.press(300, 200);
  mouse.move(300, 125);  // 75 px up = half travel
  EXPECT_NEAR(mouse.intent().v, 0.5 * p.stylus.v_at_limit, 1e-12);
  EXPECT_NEAR(mouse.intent().w, 0.0, 1e-12);
  mouse.move(270, 125);  // 30 px left = 1/5 travel
  EXPECT_NEAR(mouse.intent().w, 0.2 * p.stylus.w_at_limit, 1e-12);
  mouse.move(900, 900);  // clipped to the travel
  EXPECT_NEAR(mouse.intent().v, -p.stylus.v_at_limit, 1e-12);
  EXPECT_NEAR(mouse.intent().w, -p.stylus.w_at_limit, 1e-12);
  mouse.release();
  EXPECT_DOUBLE_EQ(mouse.intent().v, 0.0);
  EXPECT_DOUBLE_EQ(mouse.intent().w, 0.0);
}

TEST(KeyboardDrive, ArrowsAndWasdDriveAtThePilotsSpeedAndTurnRate) {
  const auto p = paper();
  viewer::KeyboardDrive k(p.pilot);
  EXPECT_TRUE(k.key(GLFW_KEY_UP, true));
  EXPECT_TRUE(k.key(GLFW_KEY_A, true));
  EXPECT_DOUBLE_EQ(k.intent().v, p.pilot.speed);
  EXPECT_DOUBLE_EQ(k.intent().w, p.pilot.max_turn_rate);
  EXPECT_TRUE(k.key(GLFW_KEY_D, true));  // left and right cancel
  EXPECT_DOUBLE_EQ(k.intent().w, 0.0);
  EXPECT_TRUE(k.key(GLFW_KEY_S, true));
  EXPECT_DOUBLE_EQ(k.intent().v, 0.0);
  EXPECT_FALSE(k.key(GLFW_KEY_G, true));  // not a driving key
  k.releaseAll();
  EXPECT_DOUBLE_EQ(k.intent().v, 0.0);
  EXPECT_TRUE(k.key(GLFW_KEY_DOWN, true));
  EXPECT_DOUBLE_EQ(k.intent().v, -p.pilot.speed);
  EXPECT_TRUE(k.key(GLFW_KEY_DOWN, false));
  EXPECT_DOUBLE_EQ(k.intent().v, 0.0);
}

TEST(GamepadDrive, StickUpIsForwardLeftIsTurnLeftWithADeadZone) {
  const auto p = paper();
  viewer::GamepadDrive g(p);
  EXPECT_DOUBLE_EQ(g.intentOf(0.05f, -0.1f).v, 0.0);  // inside the dead zone
  EXPECT_DOUBLE_EQ(g.intentOf(0.0f, -1.0f).v, p.robot.v_max);
  EXPECT_DOUBLE_EQ(g.intentOf(-1.0f, 0.0f).w, p.pilot.max_turn_rate);
  EXPECT_DOUBLE_EQ(g.intentOf(0.0f, 1.0f).v, -p.robot.v_max);
  EXPECT_GT(g.intentOf(0.0f, -0.5f).v, 0.0);
  EXPECT_LT(g.intentOf(0.0f, -0.5f).v, 0.5 * p.robot.v_max);
  EXPECT_DOUBLE_EQ(g.intentOf(std::nanf(""), 0.0f).w, 0.0);
}

#include "../../src/viewer/widgets.hpp"

TEST(KeyHelp, FitsMujocosOverlayAndNamesEveryControl) {
  int n = 0;
  const viewer::KeyHelp* k = viewer::keyHelp(n);
  std::string keys, actions;
  for (int i = 0; i < n; ++i) {
    keys += std::string(i ? "\n" : "") + k[i].keys;
    actions += std::string(i ? "\n" : "") + k[i].action;
  }
  EXPECT_LE(actions.size(), 500u);  // mjr_overlay cuts each column at 500 characters
  EXPECT_LE(keys.size(), 500u);
  for (const char* what : {"pause", "single step", "reset", "next", "guidance", "input", "camera", "speed", "record",
                           "path", "forces", "HUD", "plot", "stylus", "help", "quit"})
    EXPECT_NE(actions.find(what), std::string::npos) << what;
}
