#include "conav/render/golden.hpp"

#include <cmath>
#include <cstdio>

#include "conav/config/params_yaml.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/sim/episode_setup.hpp"

namespace fs = std::filesystem;

namespace conav::render {

const std::vector<GoldenCase>& goldenCases() {
  static const std::vector<GoldenCase> cases{
      {"showcase_gap_top", "configs/scenarios/showcase_gap.yaml", Camera::Top, {0.0, 2.0, 4.0}, true},
      {"showcase_gap_chase", "configs/scenarios/showcase_gap.yaml", Camera::Chase, {2.5}, false},
      {"showcase_slalom_top", "configs/scenarios/showcase_slalom.yaml", Camera::Top, {0.0, 2.5, 5.0}, true},
      {"showcase_slalom_stylus", "configs/scenarios/showcase_slalom.yaml", Camera::Stylus, {3.0}, false},
  };
  return cases;
}

Image halve(const Image& in) {
  Image out;
  out.width = in.width / 2;
  out.height = in.height / 2;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const int sum = in.at(2 * x, 2 * y)[c] + in.at(2 * x + 1, 2 * y)[c] + in.at(2 * x, 2 * y + 1)[c] +
                        in.at(2 * x + 1, 2 * y + 1)[c];
        out.rgb[3 * (static_cast<std::size_t>(y) * out.width + x) + c] = static_cast<std::uint8_t>((sum + 2) / 4);
      }
  return out;
}

std::vector<GoldenFrame> renderGoldenCase(const GoldenCase& golden, const fs::path& source_dir) {
  io::EpisodeSpec spec;
  try {
    spec.params = config::loadParams((source_dir / "configs/paper.yaml").string());
    spec.scenario = io::loadScenario((source_dir / golden.scenario).string(), spec.params);
  } catch (const std::exception& e) {
    throw RenderError(std::string("golden case ") + golden.name + ": " + e.what());
  }
  spec.scenario.source = golden.scenario;  // the caption must not depend on where the tree lives
  spec.plant = io::PlantKind::Kinematic;
  spec.op = io::OperatorKind::Pilot;
  spec.planner = io::PlannerKind::NhRrt;
  spec.condition = core::GuidanceMode::Proposed;
  spec.seed = 1;

  RenderOptions options;
  options.video.width = kGoldenRenderWidth;
  options.video.height = kGoldenRenderHeight;
  options.video.fps = kGoldenFps;
  options.camera = golden.camera;
  VideoRecorder recorder(spec.scenario, spec.params, options, {}, {});
  std::vector<GoldenFrame> frames;
  recorder.renderer().setFrameHook([&](std::int64_t frame, const OffscreenRenderer& r) {
    for (double t : golden.times) {
      if (std::llround(t * kGoldenFps) != frame) continue;
      char name[160];
      std::snprintf(name, sizeof name, "%s_t%.1f.png", golden.name.c_str(), t);
      frames.push_back({name, halve(r.image())});
    }
  });
  sim::runEpisode(spec, {&recorder});
  if (frames.size() != golden.times.size())
    throw RenderError("golden case " + golden.name + ": the episode ended before every keyframe (" +
                      std::to_string(frames.size()) + " of " + std::to_string(golden.times.size()) + ")");
  if (golden.summary) frames.push_back({golden.name + "_summary.png", halve(recorder.renderer().summaryImage())});
  return frames;
}

}  // namespace conav::render
