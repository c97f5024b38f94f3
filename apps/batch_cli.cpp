#include "apps/batch_cli.hpp"

#include <unistd.h>

#include <filesystem>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>

#include "apps/cli_common.hpp"
#include "apps/progress.hpp"
#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/pipeline/batch.hpp>
#include <fivebar/planner/generate.hpp>

namespace fivebar::cli {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) {
  if (g_signal != 0) {  // a second signal: stop now (a problem may be blocked); the next run cleans up
    io::remove_temporaries_now();
    _exit(128 + s);
  }
  g_signal = s;
  g_stop.store(true);
}


}  // namespace

void add_batch_options(CLI::App& app, BatchArgs& a) {
  app.add_option("--generate", a.generate, "write N random valid crossing problems (-o FILE.yaml|.csv, default stdout)");
  app.add_option("--seed", a.seed, "with --generate or --batch --trials: seed (0 to 2^64 - 1)")->capture_default_str();
  app.add_option("--batch", a.batch, "plan every problem of a problem file (.yaml or .csv) into --out-dir");
  app.add_option("--out-dir", a.out_dir, "with --batch: directory of the outputs and summary.csv");
  app.add_option("--jobs", a.jobs, "worker threads (default: all cores); outputs do not depend on it");
  app.add_option("--trials", a.trials, "with --batch --simulate: sampled plants per problem")->capture_default_str();
  app.add_option("--shard", a.shard, "with --batch: run shard K of N (problems i with i mod N = K - 1)")->capture_default_str();
  app.add_flag("--resume", a.resume, "with --batch: keep outputs of an earlier run that are complete and valid");
  app.add_option("--merge", a.merge, "merge the shard summaries found in these directories (-o FILE, default DIR/summary.csv)")
      ->expected(1, -1);
}

int run_batch_mode(const CLI::App& app, const BatchArgs& a, const LimitArgs& limits, const std::string& robot_arg,
                   const std::string& mode_s, const std::string& out_path, const std::string& format, bool simulate,
                   bool quiet) {
  const int modes = (app.count("--generate") > 0) + !a.batch.empty() + !a.merge.empty();
  if (modes > 1) {
    std::string given;
    for (const char* name : {"--generate", "--batch", "--merge"})
      if (app.count(name)) given += (given.empty() ? "" : " and ") + std::string(name);
    throw BadInput{given, "--generate, --batch and --merge are separate runs; give one"};
  }
  if (app.count("--generate") && a.generate <= 0)
    throw BadInput{"--generate", std::to_string(a.generate) + " must be a positive number of problems"};
  std::string robot_path = robot_arg;

  if (!a.merge.empty()) {
    refuse_options_except(app, {"--merge", "--output", "--quiet"}, "--merge");
    const std::string out = out_path.empty() ? a.merge.front() + "/summary.csv" : out_path;
    if (out != "-" && io::extension_of(out) != ".csv")
      throw BadInput{"-o", "'" + out + "': the merged summary is CSV; name it .csv (or '-' for standard output)"};
    for (const std::string& d : a.merge) {  // never over one of its own shards or run records
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(d, ec))
        if (e.path().filename().string().rfind("summary-", 0) == 0)
          refuse_output_over_inputs(out_path.empty() ? "--merge" : "-o", out, {{"--merge shard", e.path().string()}});
    }
    const Result<void, pipeline::Failure> m = pipeline::merge_summaries(a.merge, out, &std::cout);
    if (m.error.kind == pipeline::Failure::internal_error) throw std::runtime_error(m.error.message);  // exit 4
    if (!m.ok()) throw BadInput{m.error.kind == pipeline::Failure::write_failed ? "-o" : "--merge", m.error.message};
    if (!quiet) std::fprintf(stderr, "fivebar-plan: merged shard summaries into %s\n", out == "-" ? "standard output" : out.c_str());
    return kOk;
  }

  if (app.count("--generate")) {
    refuse_options_except(app, {"--generate", "--seed", "--jobs", "--robot", "--working-mode", "--output", "--quiet"},
                          "--generate");
    if (a.generate > 10000000) throw BadInput{"--generate", std::to_string(a.generate) + " must be at most 10^7"};
    const std::string ext = out_path.empty() || out_path == "-" ? ".yaml" : io::extension_of(out_path);
    if (ext != ".yaml" && ext != ".yml" && ext != ".csv")
      throw BadInput{"-o", "'" + out_path + "': problem files are .yaml, .yml or .csv"};
    const Robot robot = load_robot_for(robot_path, mode_s);
    refuse_output_over_inputs("-o", out_path, {{"--robot", robot_path}});
    const std::vector<pipeline::BatchProblem> probs = pipeline::generate_batch(robot, a.generate, parse_seed(a.seed), jobs_or_cores(app, a.jobs));
    const std::vector<io::ProblemRecord> records = pipeline::records_of(probs);
    std::ostringstream comment;
    comment << probs.size() << " crossing problems generated by fivebar-plan " FIVEBAR_VERSION " --generate "
            << a.generate << " --seed " << parse_seed(a.seed) << " for " << robot.name << " (" << robot_path << ")";
    // Short of N: the file holds the ones found and exit 1 says so; none found writes nothing (a
    // file of no problems is one the batch refuses).
    const long attempts = GenerateOptions{}.max_attempts_per_problem;
    auto short_of = [&] {
      std::fprintf(stderr,
                   "fivebar-plan: only %zu of %ld problems found (%ld random tries each: the workspace, the "
                   "reduced-model region and the torque limit of %s leave few valid crossings)\n",
                   probs.size(), a.generate, attempts, robot_path.c_str());
      return kNotValidated;
    };
    if (probs.empty()) return short_of();
    auto write = [&](std::ostream& os) {
      if (ext == ".csv") {
        if (const Result<void, io::IoFailure> w = io::write_problems_csv(os, records); !w.ok()) throw BadInput{"-o", w.error.message};
      }
      else io::write_problems_yaml(os, records, comment.str());
    };
    if (out_path.empty() || out_path == "-") {
      if (const Result<void, io::WriteFailure> w = io::write_stream(std::cout, write); !w.ok())
        throw_stream_failure("-o", w.error);
    } else if (const Result<void, io::WriteFailure> w = io::write_file_atomic(out_path, write); !w.ok()) {
      throw BadInput{"-o", w.error.message};
    }
    if (!quiet && !out_path.empty() && out_path != "-")
      std::fprintf(stderr, "fivebar-plan: wrote %zu problems to %s\n", probs.size(), out_path.c_str());
    return static_cast<long>(probs.size()) < a.generate ? short_of() : kOk;
  }

  // --batch
  refuse_options_except(app,
                        {"--batch", "--out-dir", "--jobs", "--simulate", "--trials", "--seed", "--shard", "--resume",
                         "--format", "--robot", "--working-mode", "--quiet", "--joint-velocity-limit",
                         "--joint-acceleration-limit", "--task-speed-limit"},
                        "--batch");
  if (a.out_dir.empty()) throw BadInput{"--out-dir", "--batch needs --out-dir DIR"};
  pipeline::BatchOptions o;
  o.out_dir = a.out_dir;
  o.format = format.empty() ? "csv" : format;
  if (o.format != "csv" && o.format != "yaml") throw BadInput{"--format", "'" + o.format + "' is not one of csv, yaml"};
  o.jobs = jobs_or_cores(app, a.jobs);
  o.simulate = simulate;
  o.trials = a.trials;
  if (a.trials < 1 || a.trials > 1000000) throw BadInput{"--trials", std::to_string(a.trials) + " must be in 1..10^6"};
  if (app.count("--trials") && !simulate) throw BadInput{"--trials", "needs --simulate"};
  if (app.count("--seed") && a.trials < 2)
    throw BadInput{"--seed", "seeds the sampled plants of --simulate --trials N (N > 1); it does not apply without them"};
  o.seed = parse_seed(a.seed);
  {
    int k = 0, n = 0;
    const size_t slash = a.shard.find('/');
    auto whole = [](const std::string& t, int& v) {  // 1..kMaxShards, digits only
      if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos) return false;
      v = std::stoi(t);
      return v >= 1 && v <= pipeline::kMaxShards;
    };
    if (slash == std::string::npos || !whole(a.shard.substr(0, slash), k) || !whole(a.shard.substr(slash + 1), n) || k > n)
      throw BadInput{"--shard", "'" + a.shard + "' is not K/N with 1 <= K <= N <= " + std::to_string(pipeline::kMaxShards)};
    o.shard = k, o.shards = n;
    o.sharded = app.count("--shard") > 0;
  }
  o.resume = a.resume;
  o.stop = &g_stop;
  Robot robot = load_robot_for(robot_path, mode_s);
  apply_limit_options(app, limits, robot);
  Result<std::vector<pipeline::BatchProblem>, io::IoFailure> problems =
      a.batch == "-" ? pipeline::parse_problems(read_stdin("--batch"), "<stdin>") : pipeline::load_problems(a.batch);
  if (!problems.ok()) throw BadInput{"--batch", problems.error.message};
  pipeline::resolve_segment_points(robot, problems.value);
  // No output of the run (a trajectory, the summary) may be the problem file or the robot file.
  const fs::path dir(o.out_dir);
  refuse_output_over_inputs("--out-dir", (dir / pipeline::summary_name(o.shard, o.shards, o.sharded)).string(),
                            {{"--batch", a.batch}, {"--robot", robot_path}});
  for (const pipeline::BatchProblem& p : problems.value) {
    const fs::path target = dir / (p.id + (o.format == "yaml" ? ".yaml" : ".csv"));
    refuse_output_over_inputs("--out-dir", target.string(), {{"--batch", a.batch}, {"--robot", robot_path}});
    if (p.chain && o.format == "csv")  // a chain writes its sidecar too (README "Problem files")
      refuse_output_over_inputs("--out-dir", io::sidecar_path(target.string()), {{"--batch", a.batch}, {"--robot", robot_path}});
    // Before any problem runs: a directory or a FIFO where a trajectory goes would stop (or block)
    // the batch half-way, after other problems were written.
    std::error_code ec;
    if (const fs::file_status st = fs::status(target, ec); fs::exists(st) && !fs::is_regular_file(st))
      throw BadInput{"--out-dir", target.string() + ": " +
                                      (fs::is_directory(st) ? "is a directory" : "is not a regular file") +
                                      " where problem '" + p.id.substr(0, 40) + "' writes its trajectory"};
    if (const fs::path side = io::sidecar_path(target.string()); p.chain && o.format == "csv")
      if (const fs::file_status st = fs::status(side, ec); fs::exists(st) && !fs::is_regular_file(st))
        throw BadInput{"--out-dir", side.string() + ": " + (fs::is_directory(st) ? "is a directory" : "is not a regular file") +
                                        " where problem '" + p.id.substr(0, 40) + "' writes its trajectory's sidecar"};
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ProgressPrinter bar("fivebar-plan", quiet);
  const ProgressCallback<pipeline::BatchProgress> show = bar.callback<pipeline::BatchProgress>([](const pipeline::BatchProgress& p) {
    return ProgressText{p.done, p.total, p.seconds, "problems",
                        {std::to_string(p.failed) + " failed", std::to_string(p.reused) + " reused"}};
  });
  const Result<pipeline::BatchResult, pipeline::Failure> run =
      pipeline::run_batch(robot, robot_path, problems.value, o, show.call, show.period);
  bar.finish();
  if (run.error.kind == pipeline::Failure::internal_error) throw std::runtime_error(run.error.message);  // exit 4
  if (!run.ok()) throw BadInput{"--out-dir", run.error.message};
  const pipeline::BatchResult& r = run.value;
  std::signal(SIGINT, remove_temporaries_and_die);
  std::signal(SIGTERM, remove_temporaries_and_die);
  if (r.interrupted) {
    std::fprintf(stderr, "fivebar-plan: interrupted: %ld of %ld problems done, no summary written; run again with --resume to finish\n",
                 r.ok + r.failed, r.total);
    return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT);
  }
  if (!quiet)
    std::fprintf(stderr, "fivebar-plan: %ld problems (shard %d/%d): %ld ok, %ld failed, %ld reused, in %.2f s on %d job(s); summary %s\n",
                 r.total, o.shard, o.shards, r.ok, r.failed, r.reused, r.seconds, o.jobs, r.summary_path.c_str());
  return r.failed > 0 ? kNotValidated : kOk;
}

}  // namespace fivebar::cli
