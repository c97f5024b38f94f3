// fivebar-plan --generate, --batch and --merge: problem sets, batch runs and shard merging as CLI
// modes (README "Batch runs"). Kept apart from the planner's options in fivebar-plan.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "apps/cli_common.hpp"

namespace fivebar::cli {

struct BatchArgs {
  long generate = 0;            // --generate N
  std::string seed = "1";       // --seed (parse_seed)
  std::string batch;            // --batch FILE
  std::string out_dir;          // --out-dir DIR
  int jobs = 0;                 // --jobs (jobs_or_cores)
  long trials = 1;              // --trials (with --simulate)
  std::string shard = "1/1";    // --shard K/N
  bool resume = false;          // --resume
  std::vector<std::string> merge;  // --merge DIR...
  bool active() const { return generate > 0 || !batch.empty() || !merge.empty(); }
};

void add_batch_options(CLI::App& app, BatchArgs& args);

// Runs the mode after app.parse(). Shared options come from the caller (--robot, --working-mode,
// -o, --format, --simulate, -q). Returns the exit code; throws BadInput and the io errors.
// `limits`: --joint-velocity-limit etc. (cli_common.hpp), applied to the robot for every problem.
int run_batch_mode(const CLI::App& app, const BatchArgs& args, const LimitArgs& limits, const std::string& robot_path,
                   const std::string& mode, const std::string& out_path, const std::string& format, bool simulate,
                   bool quiet);

}  // namespace fivebar::cli
