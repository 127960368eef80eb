// `conav suite compare`'s outputs: compare.md, compare.html, compare.json and the videos of the changed cases.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>

#include "conav/plot/plot.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/io/logs.hpp"
#include "conav/suite/suite.hpp"

namespace conav::suite {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string html(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Text for a Markdown table cell or code span: no '|', '`' or line breaks of its own.
std::string md(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '`') out += '\'';
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

std::string caption(const char* who, const CaseMetrics& m) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %s after %.2f s", who, m.outcome.c_str(), m.duration_s);
  return buf;
}

/// The run folder of a case, when the result has it.
std::optional<fs::path> runFolder(const SuiteResult& r, const CaseMetrics* m) {
  if (m == nullptr || r.root.empty() || m->dir.empty()) return std::nullopt;
  const fs::path d = r.root / m->dir;
  std::error_code ec;
  if (!fs::exists(d / "log.csv", ec)) return std::nullopt;
  return d;
}

struct Media {
  std::string video, still, figure;  ///< relative to the comparison folder; empty: none
  std::string note;          ///< why there is none, or what it shows
};

const char* section(Change c) {
  switch (c) {
    case Change::Regression: return "Regressions";
    case Change::Missing: return "Missing cases";
    case Change::Improvement: return "Improvements";
    case Change::Added: return "Added cases";
    case Change::Unchanged: return "Unchanged";
  }
  return "Unchanged";
}

/// "0.2301 → 0.1950 (worse)" for a changed metric, the value alone otherwise.
std::string cell(const MetricChange& m) {
  if (m.baseline == m.now) return m.now;
  return m.baseline + " → " + m.now + (m.worse ? " (worse)" : m.better ? " (better)" : "");
}

/// The video, still and figure of one changed case (`after`: the new run's folder); throws when one cannot be made.
void makeCaseMedia(const fs::path& dir, const CaseComparison& c, const SuiteResult& baseline, const fs::path& after,
                   const render::RenderOptions& half, const std::function<void(const std::string&)>& log, Media& m) {
  io::prepareOutputDir(dir / "videos");
  io::prepareOutputDir(dir / "figures");
  const fs::path video = dir / "videos" / (c.name + ".mp4"), still = dir / "videos" / (c.name + ".png");
  const render::EpisodeFiles b_files = render::readEpisodeFiles(after, std::nullopt);
  const auto before = c.baseline != nullptr && c.baseline->outcome != "error" ? runFolder(baseline, c.baseline)
                                                                              : std::nullopt;
  if (before) {
    const render::EpisodeFiles a_files = render::readEpisodeFiles(*before, std::nullopt);
    const render::RenderStats s = render::renderSideBySide(a_files, caption("baseline", *c.baseline), b_files,
                                                           caption("new", *c.now), half, video, still);
    m.note = "baseline left, new right";
    if (log) log(c.name + ": side-by-side video, " + std::to_string(s.frames) + " frames");
  } else {
    render::EpisodeReplay replay(b_files, half, video, still);
    replay.renderer().setCaption(caption("new", *c.now));
    while (replay.advance()) {
    }
    replay.renderer().finish(caption("new", *c.now));
    m.note = "the new run (the baseline holds metrics only)";
    if (log) log(c.name + ": video of the new run, " + std::to_string(replay.renderer().stats().frames) + " frames");
  }
  m.video = "videos/" + c.name + ".mp4";
  m.still = "videos/" + c.name + ".png";
  // The paper's Fig. 5 of each run, baseline above new, in PNG and PDF.
  std::vector<plot::EpisodeFigure> figures;
  if (before) {
    figures.push_back(plot::readEpisodeFigure(*before));
    figures.back().title = "baseline — " + figures.back().title;
  }
  figures.push_back(plot::readEpisodeFigure(after));
  figures.back().title = "new — " + figures.back().title;
  const double w = plot::kEpisodeFigureWidth, h = plot::kEpisodeFigureHeight;
  plot::writeFigure(dir / "figures" / c.name, w, h * static_cast<double>(figures.size()), [&](plot::Painter& p) {
    for (std::size_t k = 0; k < figures.size(); ++k)
      plot::drawEpisodeFigure(p, {0, h * static_cast<double>(k), w, h}, figures[k]);
  });
  m.figure = "figures/" + c.name + ".png";
}

/// The media of every regression and improvement (with --videos), or why a case has none.
std::vector<Media> makeMedia(const fs::path& dir, const Comparison& comparison, const SuiteResult& baseline,
                             const SuiteResult& now, const CompareOptions& options,
                             const std::function<void(const std::string&)>& log) {
  std::vector<Media> media(comparison.cases.size());
  render::RenderOptions half;
  half.video.width = options.width;
  half.video.height = options.height;
  half.video.fps = options.fps;
  if (options.videos) render::checkRenderOptions(half);
  for (std::size_t i = 0; i < comparison.cases.size(); ++i) {
    const CaseComparison& c = comparison.cases[i];
    if (c.change != Change::Regression && c.change != Change::Improvement) continue;
    Media& m = media[i];
    if (!options.videos) continue;
    const auto after = runFolder(now, c.now);
    if (!after) {
      m.note = "no video: the new result has no run folder for this case";
      continue;
    }
    if (c.now->outcome == "error") {
      m.note = "no video: the new run of this case is an error (" + c.now->error + ")";
      continue;
    }
    // A case whose media cannot be made says why in the tables; the verdict and the exit code stand.
    try {
      makeCaseMedia(dir, c, baseline, *after, half, log, m);
    } catch (const std::exception& e) {
      m.note = std::string("no video: ") + e.what();
      m.video.clear();
      m.still.clear();
      m.figure.clear();
      if (log) log(c.name + ": " + m.note);
    }
  }
  return media;
}

/// The counts line and the tolerances line that both reports open with.
struct Headline {
  std::string counts, tolerances;
};

Headline headline(const Comparison& comparison, const SuiteResult& now) {
  char head[256];
  std::snprintf(head, sizeof head, "%d regressions, %d improvements, %d unchanged, %d added, %d missing",
                comparison.regressions, comparison.improvements, comparison.unchanged, comparison.added,
                comparison.missing);
  char tol[256];
  std::snprintf(tol, sizeof tol,
                "\nTolerances: time to goal %g s, closest approach %g m, final goal distance %g m, max |f| %g, "
                "plan failures %d.\n",
                now.tolerances.time_to_goal_s, now.tolerances.closest_approach_m,
                now.tolerances.final_goal_distance_m, now.tolerances.max_force, now.tolerances.plan_failures);
  return {head, tol};
}

std::string markdownReport(const Comparison& comparison, const SuiteResult& baseline, const SuiteResult& now,
                           const std::vector<Media>& media, const Headline& head) {
  std::string text = "# Suite comparison\n\nBaseline: `" + md(baseline.suite) + "`" +
                     (baseline.root.empty() ? " (metrics only)" : " (" + md(baseline.root.string()) + ")") +
                     "\n\nNew: `" + md(now.suite) + "` (" + md(now.root.string()) + ")\n\n**" + head.counts + "**\n";
  text += head.tolerances;
  const char* current = nullptr;
  for (std::size_t i = 0; i < comparison.cases.size(); ++i) {
    const CaseComparison& c = comparison.cases[i];
    if (current == nullptr || std::string(current) != section(c.change)) {
      current = section(c.change);
      text += std::string("\n## ") + current + "\n\n";
      if (c.change != Change::Added && c.change != Change::Missing)
        text += "| case | outcome | time to goal (s) | closest approach (m) | final goal distance (m) | max \\|f\\| | "
                "plan failures | video |\n|---|---|---|---|---|---|---|---|\n";
    }
    if (c.change == Change::Added || c.change == Change::Missing) {
      const CaseMetrics& m = c.change == Change::Added ? *c.now : *c.baseline;
      text += "- `" + md(c.name) + "` (" + md(m.scene) + ", " + m.plant + "): " + m.outcome + "\n";
      continue;
    }
    text += "| `" + md(c.name) + "` |";
    for (const MetricChange& m : c.metrics) text += " " + md(cell(m)) + " |";
    text += media[i].video.empty() ? " " + md(media[i].note) + " |\n"
                                   : " [video](" + media[i].video + "), [figure](" + media[i].figure + ") |\n";
  }
  return text;
}

/// A regression's or improvement's own section: its metrics, then its video, still and figure.
std::string htmlChangedCase(const CaseComparison& c, const Media& media) {
  std::string h = "<h3><code>" + html(c.name) + "</code> — " + html(c.now->scene) + ", " + html(c.now->plant) +
                  "</h3>\n<table><tr>";
  for (const MetricChange& m : c.metrics) h += "<th>" + html(m.metric) + "</th>";
  h += "</tr><tr>";
  for (const MetricChange& m : c.metrics)
    h += std::string("<td") + (m.worse ? " class=\"worse\"" : m.better ? " class=\"better\"" : "") + ">" +
         html(cell(m)) + "</td>";
  h += "</tr></table>\n";
  if (!media.video.empty())
    h += "<p>" + html(media.note) + "</p>\n<video controls loop muted src=\"" + html(media.video) +
         "\"></video>\n<br><img alt=\"" + html(c.name) + "\" src=\"" + html(media.still) + "\">\n<br><img alt=\"" +
         html(c.name) + ": force and distances over time\" src=\"" + html(media.figure) + "\">\n";
  else if (!media.note.empty())
    h += "<p>" + html(media.note) + "</p>\n";
  return h;
}

/// compare.html: one file, the media by relative path, so that a browser opens it from disk.
std::string htmlReport(const Comparison& comparison, const SuiteResult& baseline, const SuiteResult& now,
                       const std::vector<Media>& media, const Headline& head) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>conav suite comparison</title>\n"
                  "<style>body{font-family:DejaVu Sans,sans-serif;margin:2em;color:#222}table{border-collapse:collapse}"
                  "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}.worse{color:#b00020;font-weight:bold}"
                  ".better{color:#0a7a2f;font-weight:bold}video,img{max-width:100%;margin:0.5em 0}"
                  "h2{margin-top:1.5em}</style></head><body>\n<h1>Suite comparison</h1>\n";
  h += "<p>Baseline: <code>" + html(baseline.suite) + "</code>" +
       (baseline.root.empty() ? " (metrics only)" : " (" + html(baseline.root.string()) + ")") + "<br>New: <code>" +
       html(now.suite) + "</code> (" + html(now.root.string()) + ")</p>\n<p><b>" + html(head.counts) + "</b></p>\n<p>" +
       html(head.tolerances.substr(1)) + "</p>\n";
  const char* current = nullptr;
  bool open_table = false;
  for (std::size_t i = 0; i < comparison.cases.size(); ++i) {
    const CaseComparison& c = comparison.cases[i];
    if (current == nullptr || std::string(current) != section(c.change)) {
      if (open_table) h += "</table>\n";
      open_table = false;
      current = section(c.change);
      h += std::string("<h2>") + current + "</h2>\n";
    }
    if (c.change == Change::Added || c.change == Change::Missing) {
      const CaseMetrics& m = c.change == Change::Added ? *c.now : *c.baseline;
      h += "<p><code>" + html(c.name) + "</code> (" + html(m.scene) + ", " + html(m.plant) + "): " + html(m.outcome) +
           "</p>\n";
      continue;
    }
    if (c.change == Change::Regression || c.change == Change::Improvement) {
      h += htmlChangedCase(c, media[i]);
      continue;
    }
    if (!open_table) {
      h += "<table><tr><th>case</th>";
      for (const MetricChange& m : c.metrics) h += "<th>" + html(m.metric) + "</th>";
      h += "</tr>\n";
      open_table = true;
    }
    h += "<tr><td><code>" + html(c.name) + "</code></td>";
    for (const MetricChange& m : c.metrics) h += "<td>" + html(cell(m)) + "</td>";
    h += "</tr>\n";
  }
  if (open_table) h += "</table>\n";
  h += "</body></html>\n";
  return h;
}

/// compare.json, for a lab's own CI scripts.
json jsonReport(const Comparison& comparison, const std::vector<Media>& media) {
  json j;
  j["regressions"] = comparison.regressions;
  j["improvements"] = comparison.improvements;
  j["unchanged"] = comparison.unchanged;
  j["added"] = comparison.added;
  j["missing"] = comparison.missing;
  j["exit_code"] = comparison.exitCode();
  j["cases"] = json::array();
  for (std::size_t i = 0; i < comparison.cases.size(); ++i) {
    const CaseComparison& c = comparison.cases[i];
    json metrics = json::object();
    for (const MetricChange& m : c.metrics)
      metrics[m.metric] = {{"baseline", m.baseline}, {"new", m.now}, {"worse", m.worse}, {"better", m.better}};
    j["cases"].push_back({{"name", c.name},
                          {"change", toString(c.change)},
                          {"metrics", metrics},
                          {"video", media[i].video},
                          {"figure", media[i].figure},
                          {"still", media[i].still}});
  }
  return j;
}

}  // namespace

void writeComparison(const fs::path& dir, const Comparison& comparison, const SuiteResult& baseline,
                     const SuiteResult& now, const CompareOptions& options,
                     const std::function<void(const std::string&)>& log) {
  io::prepareOutputDir(dir);
  const std::vector<Media> media = makeMedia(dir, comparison, baseline, now, options, log);
  const Headline head = headline(comparison, now);
  io::writeFileAtomic(dir / "compare.md", markdownReport(comparison, baseline, now, media, head));
  io::writeFileAtomic(dir / "compare.html", htmlReport(comparison, baseline, now, media, head));
  const json j = jsonReport(comparison, media);
  io::writeFileAtomic(dir / "compare.json", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

}  // namespace conav::suite
