// The viewer's pieces that need no window: the overlay toggles' spec, the camera names and their cycle, the
// recording and screenshot names, the order in which ] and [ step through the scenarios, and that its
// messages reach the log sink.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "camera.hpp"
#include "capture.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/core/log.hpp"
#include "scenario_list.hpp"
#include "scene_view.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace {

core::Params paper() { return config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml"); }

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("conav_viewer_pieces_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(ViewerToggles, TheViewersOwnNamesMixWithTheRenderersOverlays) {
  struct Want {
    const char* spec;
    bool stylus, status, help, path, forces, force_marks;
  };
  const Want wants[] = {
      {"none,stylus", true, false, false, false, false, false},
      {"all,-status,help,-path", true, false, true, false, true, false},
      {"-stylus", false, true, false, true, true, false},  // the renderer's defaults stay
  };
  for (const Want& w : wants) {
    const viewer::Toggles t = viewer::parseToggles(w.spec);
    EXPECT_EQ(t.stylus, w.stylus) << w.spec;
    EXPECT_EQ(t.status, w.status) << w.spec;
    EXPECT_EQ(t.help, w.help) << w.spec;
    EXPECT_EQ(t.r.path, w.path) << w.spec;
    EXPECT_EQ(t.r.forces, w.forces) << w.spec;
    EXPECT_EQ(t.r.force_marks, w.force_marks) << w.spec;
  }
}

TEST(ViewerCamera, NamesRoundTripAndCKeyCyclesThroughAllFour) {
  for (viewer::Cam c : {viewer::Cam::Top, viewer::Cam::Chase, viewer::Cam::Stylus, viewer::Cam::Free})
    EXPECT_EQ(viewer::parseCam(viewer::camName(c)), c);
  try {
    viewer::parseCam("side");
    FAIL() << "an unknown camera name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'side'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("chase"), std::string::npos);
  }
  viewer::ViewCamera cam(viewer::Cam::Stylus);
  cam.cycle(nullptr);  // no model yet: the kind changes, nothing is applied
  EXPECT_EQ(cam.kind(), viewer::Cam::Free);
  cam.cycle(nullptr);
  EXPECT_EQ(cam.kind(), viewer::Cam::Top);
}

TEST(ViewerCapture, NamesNeverReuseAFileOrAFolderNamedBefore) {
  const fs::path d = freshDir("capture");
  EXPECT_EQ(viewer::uniquePath(d / "shot", ".png"), d / "shot.png");
  std::ofstream(d / "shot.png") << "x";
  EXPECT_EQ(viewer::uniquePath(d / "shot", ".png"), d / "shot-2.png");
  std::ofstream(d / "shot-2.png") << "x";
  EXPECT_EQ(viewer::uniquePath(d / "shot", ".png"), d / "shot-3.png");

  viewer::RecordingNames names;
  const fs::path a = names.next(d / "recordings", "gap"), b = names.next(d / "recordings", "gap");
  EXPECT_NE(a, b);  // also within one second, before either folder exists
  EXPECT_EQ(a.parent_path(), d / "recordings");
  EXPECT_EQ(a.filename().string().rfind("gap-", 0), 0u) << a;
  EXPECT_EQ(a.filename().string().size(), std::string("gap-YYYYMMDD-HHMMSS").size()) << a;
}

TEST(ViewerScenarioList, StartsAtTheGivenFileThenTheFoldersOthersInNameOrderAndWraps) {
  const fs::path d = freshDir("scenarios");
  const fs::path gap = fs::path(CONAV_SOURCE_DIR) / "configs/scenarios/showcase_gap.yaml";
  for (const char* name : {"a.yaml", "b.yaml", "c.yml"}) fs::copy_file(gap, d / name);
  std::ofstream(d / "d.yaml") << "start: [0, 0\n";  // does not load
  std::ofstream(d / "notes.txt") << "not a scenario\n";

  viewer::ViewerOptions o;
  o.scenario = (d / "b.yaml").string();
  viewer::ScenarioList list(o, paper());
  EXPECT_EQ(list.stem(), "b");
  EXPECT_EQ(list.plannerSeed(), 1u);  // --seed not given
  std::string error;
  ASSERT_TRUE(list.step(+1, error));
  EXPECT_EQ(list.stem(), "c");
  EXPECT_FALSE(list.step(+1, error));  // d.yaml: stays at c and says why
  EXPECT_EQ(list.stem(), "c");
  EXPECT_NE(error.find("cannot load the next scenario"), std::string::npos) << error;
  ASSERT_TRUE(list.step(-1, error));
  ASSERT_TRUE(list.step(-1, error));  // before the first: the last of the ring
  EXPECT_EQ(list.stem(), "a");
  ASSERT_TRUE(list.step(+1, error));
  EXPECT_EQ(list.stem(), "b");
}

TEST(ViewerScenarioList, RandomScenariosStepBySeedAndNotBelowZero) {
  viewer::ViewerOptions o;
  o.seed = 0;
  viewer::ScenarioList list(o, paper());
  EXPECT_EQ(list.stem(), "seed0");
  std::string error;
  ASSERT_TRUE(list.step(-1, error));
  EXPECT_EQ(list.stem(), "seed0");
  ASSERT_TRUE(list.step(+1, error));
  EXPECT_EQ(list.stem(), "seed1");
  EXPECT_EQ(list.plannerSeed(), 1u);
  EXPECT_EQ(list.name(), "random seed 1");
}

TEST(ViewerMessages, BadInputIsReportedToTheLogSinkBeforeAnyWindowOpens) {
  struct Message {
    log::Level level;
    std::string source, text;
  };
  std::vector<Message> got;
  const log::ScopedSink sink([&](log::Level level, std::string_view source, std::string_view text) {
    got.push_back({level, std::string(source), std::string(text)});
  });
  viewer::ViewerOptions o;
  o.config = std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml";
  o.seed = 3;
  o.camera = "side";
  EXPECT_EQ(viewer::runViewer(o), viewer::kExitBadInput);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].level, log::Level::error);
  EXPECT_EQ(got[0].source, "conav-view");
  EXPECT_NE(got[0].text.find("unknown camera 'side'"), std::string::npos) << got[0].text;
}
