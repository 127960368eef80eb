#include "conav/experiment/batch.hpp"

#include <string>
#include <vector>

#include "batch_internal.hpp"

namespace conav::experiment {

using detail::num;

namespace {

std::string rangeText(int a, int b) {  // inclusive
  return a == b ? "trial " + std::to_string(a) : "trials " + std::to_string(a) + ".." + std::to_string(b);
}

}  // namespace

BatchResult mergeBatches(const std::vector<BatchResult>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw BatchError("nothing to merge: give the shard directories");
  auto name = [&](std::size_t i) { return "'" + (i < names.size() ? names[i] : std::to_string(i)) + "'"; };
  const BatchMeta& m0 = parts.front().meta;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const BatchMeta& m = parts[i].meta;
    auto same = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b)
        throw BatchError("cannot merge: " + name(i) + " has " + what + " " + b + " but " + name(0) + " has " + a +
                         " (shards of one sweep share protocol, config hash, plant, operator, planner, condition, "
                         "seed, trials and trajectory period)");
    };
    same("protocol", m0.protocol, m.protocol);
    same("config_hash", m0.config_hash, m.config_hash);
    same("plant", m0.plant, m.plant);
    same("operator", m0.op, m.op);
    same("planner", m0.planner, m.planner);
    same("condition", m0.condition, m.condition);
    same("seed", std::to_string(m0.seed), std::to_string(m.seed));
    same("trials", std::to_string(m0.trials), std::to_string(m.trials));
    same("trajectory period", num(m0.trajectory_period), num(m.trajectory_period));
    same("repeats", std::to_string(m0.repeats), std::to_string(m.repeats));
    std::string a, b;
    for (const auto& f : m0.scenarios) a += f + " ";
    for (const auto& f : m.scenarios) b += f + " ";
    same("scenario files", a.empty() ? "(random)" : a, b.empty() ? "(random)" : b);
    same("scenarios_hash", m0.scenarios_hash, m.scenarios_hash);
  }

  const int n = m0.trials;
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    int overlap_first = -1, overlap_last = -1, other = -1;
    for (const TrialResult& t : parts[i].trials) {
      if (t.trial < 0 || t.trial >= n)
        throw BatchError("cannot merge: " + name(i) + " has trial " + std::to_string(t.trial) + " outside 0.." +
                         std::to_string(n - 1));
      int& o = owner[static_cast<std::size_t>(t.trial)];
      if (o >= 0) {
        if (overlap_first < 0) {
          overlap_first = t.trial;
          other = o;
        }
        overlap_last = t.trial;
      }
      o = static_cast<int>(i);
    }
    if (overlap_first >= 0)
      throw BatchError("cannot merge: " + rangeText(overlap_first, overlap_last) + " are in both " +
                       name(static_cast<std::size_t>(other)) + " (shard " +
                       parts[static_cast<std::size_t>(other)].meta.shard.str() + ") and " + name(i) + " (shard " +
                       parts[i].meta.shard.str() + "): overlapping shards; give each shard once");
  }
  std::string missing;
  int missing_count = 0;
  for (int k = 0; k < n;) {
    if (owner[static_cast<std::size_t>(k)] >= 0) {
      ++k;
      continue;
    }
    int e = k;
    while (e + 1 < n && owner[static_cast<std::size_t>(e + 1)] < 0) ++e;
    missing += (missing.empty() ? "" : ", ") + rangeText(k, e);
    missing_count += e - k + 1;
    k = e + 1;
  }
  if (missing_count > 0)
    throw BatchError("cannot merge: missing " + missing + " (" + std::to_string(missing_count) + " of " +
                     std::to_string(n) + " trials are in none of the inputs); run the missing shards (K = " +
                     std::to_string(m0.shard.count) + ") and merge all of them");

  BatchResult out;
  out.meta = m0;
  out.meta.shard = {0, 1};
  out.meta.jobs = 0;
  out.meta.merged_from.clear();
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.meta.merged_from.push_back(i < names.size() ? names[i] : std::to_string(i));
  out.params = parts.front().params;
  out.config_text = parts.front().config_text;
  out.trials.resize(static_cast<std::size_t>(n));
  for (const BatchResult& p : parts) {
    for (const TrialResult& t : p.trials) out.trials[static_cast<std::size_t>(t.trial)] = t;
    out.scenes.insert(p.scenes.begin(), p.scenes.end());
  }
  out.elapsed_s = -1.0;
  return out;
}

namespace detail {

std::string differentSweep(const BatchMeta& found, const BatchMeta& want) {
  auto differs = [](const std::string& what, const std::string& a, const std::string& b) {
    return a == b ? std::string() : what + " " + a + " in the folder, " + b + " now; ";
  };
  std::string why = differs("config hash", found.config_hash, want.config_hash) +
                    differs("protocol", found.protocol, want.protocol) + differs("plant", found.plant, want.plant) +
                    differs("operator", found.op, want.op) + differs("planner", found.planner, want.planner) +
                    differs("condition", found.condition, want.condition) +
                    differs("seed", std::to_string(found.seed), std::to_string(want.seed)) +
                    differs("trials", std::to_string(found.trials), std::to_string(want.trials)) +
                    differs("shard", found.shard.str(), want.shard.str()) +
                    differs("trajectory period", num(found.trajectory_period), num(want.trajectory_period)) +
                    differs("repeats", std::to_string(found.repeats), std::to_string(want.repeats)) +
                    differs("suite", found.suite, want.suite) +
                    (found.scenarios == want.scenarios ? "" : std::string("scenario files; ")) +
                    (found.scenarios_hash == want.scenarios_hash ? "" : std::string("scenario contents (a scenario file or a suite case was edited); "));
  return why.empty() ? why : why.substr(0, why.size() - 2);
}

}  // namespace detail

}  // namespace conav::experiment
