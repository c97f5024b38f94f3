// Batch runs over a problem file: one output per problem written atomically, a summary row per
// problem in problem order, worker threads with results independent of their number, shards for
// clusters, resume after an interruption (README "Batch runs").
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/pipeline/pipeline.hpp>
#include <fivebar/pipeline/problems.hpp>

namespace fivebar::pipeline {

// Column order of summary.csv (README "Batch summary").
inline constexpr const char* kSummaryColumns =
    "id,status,message,start_x,start_y,singular_x,singular_y,end_x,end_y,t_cross,duration,peak_tau1,peak_tau2,"
    "objective,solver_status,verdict,success_rate,file";

// The most shards of one run (a Slurm array is at most a few thousand tasks; more only makes
// shards of zero or one problem).
inline constexpr int kMaxShards = 100000;

struct BatchOptions {
  std::string out_dir;             // created if missing
  std::string format = "csv";      // per-problem output: csv or yaml
  int jobs = 1;                    // worker threads (≥ 1)
  bool simulate = false;           // replay each plan (multi-model law)
  long trials = 1;                 // with simulate: > 1 runs that many sampled plants per problem
  std::uint64_t seed = 1;          // of the sampled plants
  int shard = 1, shards = 1;       // run problems i with i % shards == shard - 1; 1 ≤ shard ≤ shards ≤ kMaxShards
  bool sharded = false;            // --shard given: summary-K-of-N.csv (even for 1/1), for --merge
  bool resume = false;             // reuse complete, valid outputs of an earlier run
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by a signal handler) to stop cleanly
};

struct BatchProgress {
  long done = 0, total = 0, failed = 0, reused = 0;
  double seconds = 0;
};

struct BatchResult {
  long total = 0, ok = 0, failed = 0, reused = 0;
  bool interrupted = false;
  std::string summary_path;  // empty when interrupted (no partial summary is left)
  double seconds = 0;
};

// Summary file name: summary.csv, or summary-K-of-N.csv for a sharded run.
std::string summary_name(int shard, int shards, bool sharded);

// Every problem through the pipeline (pipeline.hpp), one output file and one summary row each.
// `progress` is called from the calling thread about every `progress_period` seconds and once
// at the end. Fails with write_failed (field "BatchOptions::out_dir") when the output directory is
// unusable; a problem that fails is a row of the summary, not a failure of the run.
Result<BatchResult, Failure> run_batch(const Robot& robot, const std::string& robot_file,
                                       const std::vector<BatchProblem>& problems, const BatchOptions& options,
                                       const std::function<void(const BatchProgress&)>& progress,
                                       double progress_period = 0.2);

// Merges shard summaries found in `dirs` (summary-K-of-N.csv, all K of one N) into one summary in
// problem order, byte-identical to an unsharded run's. Fails with bad_input naming what is missing
// or inconsistent, or write_failed. `out_path` "-" writes to `stream` (file column relative to the
// working directory).
Result<void, Failure> merge_summaries(const std::vector<std::string>& dirs, const std::string& out_path,
                                      std::ostream* stream = nullptr);

// Problems i = 0..n-1 generated from (seed, i) on `jobs` threads, ids "p" + zero-padded index.
std::vector<BatchProblem> generate_batch(const Robot& robot, long n, std::uint64_t seed, int jobs);

}  // namespace fivebar::pipeline
