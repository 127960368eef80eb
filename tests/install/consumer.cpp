#include <cstdio>
#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/core/guidance.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/io/scenario.hpp"
#ifdef CONAV_CONSUMER_RENDER
#include "conav/render/image_io.hpp"
#endif

// argv[1]: a folder to write into.
int main(int argc, char** argv) {
  const conav::core::Params params = conav::config::parseParams("guidance:\n  k: 3.5\n");
  conav::core::GuidanceController controller(params);
  const conav::io::Scenario s = conav::io::randomScenario(1, params);
  const auto& out = controller.update({s.start, {}, s.obstacles, nullptr});
  std::printf("consumer ok: k = %g, %zu obstacles, |f| = %g\n", params.guidance.k, s.obstacles.size(), out.f.norm());
  // conav::experiment runs a trial through conav::sim: the libraries link through the package.
  conav::experiment::BatchSpec spec;
  spec.params = params;
  spec.meta.trials = 1;
  spec.meta.trajectory_period = 0.0;
  const conav::experiment::TrialResult trial = conav::experiment::runTrial(spec, 0);
  std::printf("trial ok: %s after %.2f s\n", conav::io::toString(trial.summary.outcome), trial.summary.duration_s);
  bool ok = params.guidance.k == 3.5 && s.obstacles.size() == 5 && trial.summary.steps > 0;
#ifdef CONAV_CONSUMER_RENDER
  // conav::render's PNG round trip: links lodepng through the package.
  if (argc < 2) return 2;
  conav::render::Image image;
  image.width = 2;
  image.height = 1;
  image.rgb = {255, 0, 0, 0, 128, 255};
  const std::string png = std::string(argv[1]) + "/consumer.png";
  conav::render::writePng(png, image);
  const conav::render::Image back = conav::render::readPng(png);
  std::printf("render ok: %dx%d PNG read back\n", back.width, back.height);
  ok = ok && back.width == 2 && back.height == 1 && back.rgb == image.rgb;
#else
  (void)argc;
  (void)argv;
#endif
  return ok ? 0 : 1;
}
