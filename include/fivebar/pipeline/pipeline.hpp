// The one pipeline of the tools (README "Usage", "Batch runs"): plan -> (optimise) -> sample ->
// write -> (simulate), used by `fivebar-plan` for one crossing and by the batch runner for each
// problem of a file.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/planner/chain.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/problems/optimize.hpp>
#include <fivebar/sim/trials.hpp>
#include <fivebar/pipeline/failure.hpp>
#include <fivebar/pipeline/robust.hpp>

namespace fivebar::pipeline {

inline constexpr double kMaxRate = 1e6;  // Hz, the highest output sample rate
// The most output samples of one job (rate × duration): the samples and their text are held in
// memory, about 0.5 kB each (README "Bad input").
inline constexpr double kMaxSamples = static_cast<double>(io::kMaxTrajectorySamples);  // the readers' bound

// The field of a write_failed error when the output is standard output and its reader closed the
// pipe (`-o - | head`): the tools end quietly with exit 141 (README "Exit codes").
inline constexpr const char* kClosedPipeField = "closed_pipe";

struct Job {
  PlanRequest request;
  PlanOptions plan_options;
  std::optional<problems::OptimizeOptions> optimize;  // none: the planner's closed form
  std::optional<RobustOptions> robust;                // a robust design (README "Robust crossings"); not with optimize
  double rate = 0.0;  // Hz, output sample rate in (0, 1 MHz]; 0: the robot's control rate
  // Output: none when `output` is empty; "-" writes to `stream`. Files are written atomically.
  std::string output;
  io::TrajectoryFormat format = io::TrajectoryFormat::csv;
  std::ostream* stream = nullptr;  // for output "-"
  io::CsvColumns columns = io::CsvColumns::all();  // the CSV's columns (README "CSV columns")
  // The CSV's sidecar (io::write_csv_sidecar), written and committed with the output; "" for none.
  std::string sidecar;
  bool durable = true;             // fsync the output (off in batches: resume re-checks outputs)
  bool optimizer_timing = true;    // the optimiser's wall time in the YAML record (off in batches)
  std::string robot_file;          // recorded in the YAML output and the sidecar, with its SHA-256
  std::string robot_sha256;        // that hash when the CLI has the bytes (--robot -); else read from robot_file
  std::string version;             // recorded in the YAML output
  // Replay after writing: the nominal plant (trials 1), or `trials` plants sampled from the robot
  // file's uncertainty with `seed`; the multi-model law with the robot file's settings.
  bool simulate = false;
  long trials = 1;  // 1..10^6
  std::uint64_t seed = 1;
  int sim_jobs = 1;  // threads for the trials
};
// The range rules of a job beyond those of its request and options (rate, trials, sim_jobs).
Result<void, Failure> validate(const Job& job);

struct Outcome {
  Plan plan;
  std::optional<problems::OptimizeSummary> optimization;  // with Job::optimize, also on solver_failed
  std::optional<RobustSummary> robustness;                // with Job::robust
  double cond_threshold = 0.0;                            // the law's threshold for the plan (the robot's unless robust)
  std::vector<Sample> samples;                            // at Job::rate
  double rate = 0.0;                                      // Hz, the rate used
  Vec2 peak_tau = Vec2::Zero(), peak_qd = Vec2::Zero();   // max |.| over the samples
  std::string text;                                       // the output written (empty if none)
  std::optional<SimReport> replay;                        // simulate with trials 1
  std::optional<TrialsSummary> trials;                    // simulate with trials > 1
  bool validated = true;                                  // the replay (every trial) validated
};

// Runs the job. On failure the value holds what was done before (the optimiser's summary).
Result<Outcome, Failure> run(const Robot& robot, const Job& job);

// A chain of crossings (docs/chains.md): plan_chain -> sample_chain -> write (CSV only, with its
// sidecar listing the crossings and vias) -> replay from the samples. Shared by `fivebar-plan
// --singular P1 --via V --singular P2` and the batch's chain problems (README "Problem files").
struct ChainJob {
  ChainRequest request;
  PlanOptions plan_options;
  double rate = 0.0;  // Hz, in (0, 1 MHz]; 0: the robot's control rate
  // Output: none when `output` is empty; "-" writes the CSV to `stream`. A file is staged, and
  // committed with the sidecar right after it (a failure while staging leaves neither).
  std::string output;
  std::ostream* stream = nullptr;
  io::CsvColumns columns = io::CsvColumns::all();
  std::string sidecar;          // "" for none
  bool durable = true;          // fsync (off in batches)
  std::string robot_file;       // recorded in the sidecar, with its SHA-256
  std::string robot_sha256;     // that hash when the caller has the bytes (--robot -)
  std::string version;          // recorded in the sidecar
  // Replay after writing, from the samples as fivebar-sim replays the CSV (quintic Hermite between
  // rows; the monitor counts the det A sign changes): the nominal plant, or `trials` sampled ones.
  bool simulate = false;
  long trials = 1;
  std::uint64_t seed = 1;
  int sim_jobs = 1;
};
// The range rules of a chain job: the request's (validate(ChainRequest), field "ChainRequest::..."
// with the element's index), the rate and sample count (field "Job::rate"), trials, the stream.
Result<void, Failure> validate(const ChainJob& job);

// One segment's figures over the samples with t0 <= t <= t1 (a join row counts in both).
struct SegmentFigures {
  double t0 = 0.0, t1 = 0.0;                             // s from the chain's start
  Vec2 peak_tau = Vec2::Zero(), peak_qd = Vec2::Zero();  // max |.| over those samples
};

struct ChainOutcome {
  ChainPlan chain;
  std::vector<Sample> samples;                           // at ChainJob::rate, over the whole chain
  double rate = 0.0;                                     // Hz, the rate used
  std::vector<SegmentFigures> segments;                  // one per crossing
  Vec2 peak_tau = Vec2::Zero(), peak_qd = Vec2::Zero();  // max over the segments
  std::string text;                                      // the CSV written (empty if none)
  std::optional<SimReport> replay;                       // simulate with trials 1
  std::optional<TrialsSummary> trials;                   // simulate with trials > 1
  bool validated = true;
};

// Runs the chain job. A plan_chain refusal keeps its field ("ChainRequest::via", ...) and index,
// with the planner's kind; write failures are write_failed with field "ChainJob::output" or
// "ChainJob::sidecar"; an unreadable robot file is bad_input "Job::robot_file"; a replay that
// cannot run is bad_input "ChainJob::simulate".
Result<ChainOutcome, Failure> run_chain(const Robot& robot, const ChainJob& job);

}  // namespace fivebar::pipeline
