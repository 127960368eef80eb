#include "conav/experiment/batch.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "conav/io/logs.hpp"
#include "batch_internal.hpp"

namespace conav::experiment {

namespace fs = std::filesystem;

namespace {

/// A file kept open for appending whole rows; each append is flushed.
class Appender {
 public:
  explicit Appender(const fs::path& path) : path_(path), f_(std::fopen(path.c_str(), "ab")) {
    if (f_ == nullptr) throw io::OutputError("cannot append to '" + path.string() + "': " + std::strerror(errno));
  }
  ~Appender() {
    if (f_ != nullptr) std::fclose(f_);
  }
  Appender(const Appender&) = delete;
  Appender& operator=(const Appender&) = delete;
  void append(const std::string& text) {
    if (text.empty()) return;
    if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
      throw io::OutputError("write to '" + path_.string() + "' failed (disk full?)");
  }

 private:
  fs::path path_;
  std::FILE* f_;
};

/// The three row files of a checkpoint folder, appended to as trials finish.
class FolderRows {
 public:
  explicit FolderRows(const fs::path& dir)
      : trajectories_(dir / "trajectories.csv"), histograms_(dir / "histograms.csv"), trials_(dir / "trials.csv") {}
  void append(const TrialResult& r) {  // trials.csv last: its row says the trial is whole
    trajectories_.append(detail::trajectoryRows(r));
    histograms_.append(detail::histogramRows(r));
    trials_.append(detail::trialRow(r));
  }

 private:
  Appender trajectories_, histograms_, trials_;
};

/// One batch: the shard's trials on a pool of threads, kept by trial index, and for a run into a folder
/// appended to its files as they finish, with summary.json rewritten about once a second. The one driver
/// behind runBatch (no folder) and runBatchToDir.
class BatchRun {
 public:
  BatchRun(const BatchSpec& spec, const fs::path* dir, const ProgressFn& progress, const std::atomic<int>* stop)
      : spec_(spec), dir_(dir), progress_(progress), stop_(stop) {
    checkBatchSpec(spec);
    wall0_ = std::chrono::steady_clock::now();
    range_ = shardTrials(spec.meta.trials, spec.meta.shard);
    out_ = detail::emptyResult(spec, range_.size());
    out_.complete = false;
  }

  /// Keeps the folder's finished trials of the same sweep; returns the folder's result when it is complete.
  std::optional<BatchResult> resume(Resume resume) {
    io::prepareOutputDir(*dir_);
    if (resume != Resume::Fresh && fs::exists(*dir_ / "summary.json")) {
      try {
        BatchResult found;
        detail::readSummaryMeta(*dir_ / "summary.json", found);
        const std::string why = detail::differentSweep(found.meta, out_.meta);
        if (!why.empty()) throw BatchError("'" + dir_->string() + "' holds another sweep (" + why + ")");
        if (found.complete) {  // nothing left to run: the folder stays as it is
          BatchResult b = readBatch(*dir_);
          b.resumed = static_cast<int>(b.trials.size());
          return b;
        }
        done_ = detail::finishedTrials(*dir_, found.meta);
      } catch (const BatchError&) {
        if (resume == Resume::Same) throw;
        done_.clear();
      }
    }
    out_.resumed = static_cast<int>(done_.size());
    return std::nullopt;
  }

  BatchResult run() {
    if (dir_ != nullptr) startFolder();
    for (int k = range_.begin; k < range_.end; ++k)
      if (done_.count(k) == 0) todo_.push_back(k);
    state_.total = range_.size();
    state_.done = state_.resumed = static_cast<int>(done_.size());
    for (const auto& [trial, r] : done_) count(r);
    running_ = out_.meta.jobs;
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(running_));
    for (int j = 0; j < out_.meta.jobs; ++j) pool.emplace_back([this] { work(); });
    waitForWorkers();
    for (auto& t : pool) t.join();
    if (write_error_) std::rethrow_exception(write_error_);

    BatchResult b = snapshot(true);
    b.complete = static_cast<int>(b.trials.size()) == range_.size();
    if (dir_ != nullptr) {
      if (b.complete) {
        writeBatch(*dir_, b);  // trial order; summary.json last
      } else {
        io::writeFileAtomic(*dir_ / "summary.json", batchSummaryJson(b));
      }
    }
    return b;
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count(); }

  /// The result over the finished trials. `with_trajectories` false: what summary.json needs, without
  /// copying every trial's poses each second.
  BatchResult snapshot(bool with_trajectories) const {
    BatchResult b = out_;
    b.trials.reserve(done_.size());
    for (const auto& [trial, r] : done_) {
      b.trials.push_back(with_trajectories ? r : TrialResult{r.trial, r.summary, r.plan_time_median_s,
                                                             r.plan_time_p99_s, r.plan_time_max_s, r.force,
                                                             r.plan_time, {}, r.error});
    }
    b.elapsed_s = elapsed();
    return b;
  }

  /// The folder as the finished trials make it, rewritten whole; then rows are appended to it. The rows
  /// first, then summary.json: a folder never pairs one sweep's summary with another's rows.
  void startFolder() {
    const BatchResult b = snapshot(true);
    io::writeFileAtomic(*dir_ / "trajectories.csv", trajectoriesCsv(b.trials));
    io::writeFileAtomic(*dir_ / "histograms.csv", histogramsCsv(b.trials));
    io::writeFileAtomic(*dir_ / "trials.csv", trialsCsv(b.trials));
    io::writeFileAtomic(*dir_ / "config.yaml", b.config_text);
    io::writeFileAtomic(*dir_ / "summary.json", batchSummaryJson(b));  // "complete": false until the end
    rows_ = std::make_unique<FolderRows>(*dir_);
  }

  void count(const TrialResult& r) {
    state_.reached_goal += r.summary.reached_goal ? 1 : 0;
    state_.collisions += r.summary.collided ? 1 : 0;
  }

  /// A worker thread: the next trial to run until none is left, a stop is asked for or a write failed.
  void work() {
    for (;;) {
      if (stop_ != nullptr && stop_->load() > 0) break;
      const std::size_t k = next_.fetch_add(1);
      if (k >= todo_.size()) break;
      TrialResult r = detail::runTrialOrError(spec_, todo_[k]);
      const std::lock_guard<std::mutex> lock(mutex_);
      if (write_error_) break;
      try {
        if (rows_) rows_->append(r);
      } catch (...) {
        write_error_ = std::current_exception();
        break;
      }
      ++state_.done;
      count(r);
      state_.elapsed_s = elapsed();
      done_[r.trial] = std::move(r);
      if (progress_) progress_(state_);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    wake_.notify_all();
  }

  /// Until the workers are done; for a folder, summary.json over the finished trials about once a second,
  /// for a reader and for a kill -9.
  void waitForWorkers() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (running_ > 0) {
      if (wake_.wait_for(lock, std::chrono::seconds(1), [&] { return running_ == 0; })) break;
      if (dir_ == nullptr || write_error_) continue;
      try {
        io::writeFileAtomic(*dir_ / "summary.json", batchSummaryJson(snapshot(false)));
      } catch (...) {
        write_error_ = std::current_exception();
      }
    }
  }

  const BatchSpec& spec_;
  const fs::path* dir_;
  const ProgressFn& progress_;
  const std::atomic<int>* stop_;
  std::chrono::steady_clock::time_point wall0_;
  TrialRange range_;
  BatchResult out_;
  std::map<int, TrialResult> done_;  ///< the finished trials, by index
  std::unique_ptr<FolderRows> rows_;
  std::vector<int> todo_;
  std::atomic<std::size_t> next_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  int running_ = 0;
  std::exception_ptr write_error_;
  BatchProgress state_;
};

}  // namespace

BatchResult runBatch(const BatchSpec& spec, const ProgressFn& progress) {
  return BatchRun(spec, nullptr, progress, nullptr).run();
}

BatchResult runBatchToDir(const fs::path& dir, const BatchSpec& spec, Resume resume, const ProgressFn& progress,
                          const std::atomic<int>* stop) {
  BatchRun run(spec, &dir, progress, stop);
  if (std::optional<BatchResult> finished = run.resume(resume)) return std::move(*finished);
  return run.run();
}

}  // namespace conav::experiment
