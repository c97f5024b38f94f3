// fivebar-sim: closed-loop replay of a trajectory with single- or multi-model computed torque
// control on a true plant, and a verdict on the crossing (README "Simulation").
#include <CLI/CLI.hpp>
#include "fivebar_build_info.hpp"
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "apps/cli_common.hpp"
#include "apps/progress.hpp"
#include "apps/sim_summary.hpp"
#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/sha256.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/report/sim_files.hpp>
#include <fivebar/sim/reference.hpp>

using namespace fivebar;

namespace {

const char* kFooter =
    "Example (plan the bundled crossing, then replay it on 200 plants drawn from the robot file's\n"
    "identification uncertainty):\n"
    "  fivebar-plan --start 0.1,0.3 --singular 0.0553,0.2 --snap --end 0,0.1 -o traj.yaml\n"
    "  fivebar-sim traj.yaml --plant sampled --trials 200 --seed 1 --report report.yaml\n"
    "Exit codes: 0 validated (every trial), 1 not validated, 2 bad input (message names the input,\n"
    "its value and the reason), 141 standard output closed by its reader (| head: quietly, no\n"
    "temporary left). Log columns and the report: docs/simulation.md.\n";

// "file:line" of sample i for messages (CSV: header on line 1; YAML: sample index).
std::string where(const std::string& path, bool csv, long i) {
  return csv ? path + ":" + std::to_string(i + 2) : path + ": sample " + std::to_string(i);
}

int run(int argc, char** argv) {
  CLI::App app{"Replay a five-bar trajectory in closed loop with computed torque control (paper eq. 13-16)\n"
               "and check that the true plant crosses the Type 2 singularity as planned."};
  app.set_version_flag("--version", FIVEBAR_VERSION_TEXT("fivebar-sim"));
  app.footer(kFooter);
  std::string traj_path, robot_path, controller_s = "multi-model", plant_s, mode_s, log_path, report_path;
  double cond_threshold = 0, torque_limit = 0, tolerance = 1e-3, hold = 0.5, plant_smoothing = 0;
  double encoder_resolution = 0.0, velocity_noise = 0.0, ki = 0.0, integral_limit = 0.0, max_jump = 0.0;
  std::string friction_s, profile_s, compensation_s, engine_s = "native";
  int substeps = 0, jobs = 0;
  long trials = 1, trial = -1;
  std::string seed_text = "1";
  bool quiet = false, delay = false, strict = false;
  app.add_option("trajectory", traj_path, "trajectory file from fivebar-plan (.csv, .yaml) or any CSV with the documented columns; - reads standard input")
      ->required();
  app.add_option("--robot", robot_path, "robot file: the controller's nominal model and the plant's nominal values (default: the one the trajectory records, checked by its SHA-256; else bundled)");
  cli::LimitArgs limit_args;  // README "Limits": judged on the true plant (default: what the trajectory records, else the robot file)
  cli::add_limit_options(app, limit_args);
  app.add_option("--working-mode", mode_s, "override the robot's working mode");
  app.add_option("--controller", controller_s, "multi-model (eq. 15/16 switch) or single-model (eq. 15 always)")->capture_default_str();
  app.add_option("--cond-threshold", cond_threshold, "cond(A) above which the multi-model law uses tau = w_b (default: the trajectory's controller.cond_threshold, else the robot file)");
  app.add_option("--plant", plant_s, "nominal | scaled:m3=1.1,zz=1.05,... | box:m3=0.1,zz=0.05,... (corners, then uniform inside) | sampled, each may follow 'realistic+' (default: nominal; sampled with --trials)");
  app.add_option("--plant-profile", profile_s, "ideal | realistic: exact Coulomb friction with stiction, 16384-count encoders, one-period delay, velocity noise (docs/simulation.md \"Plant profiles\")");
  app.add_option("--engine", engine_s, "native (the task-space model) | mujoco (an independent engine; Coulomb friction as its frictionloss)")->capture_default_str();
  app.add_option("--plant-friction", friction_s, "plant friction: tanh (the model's, default) | coulomb (exact, with stiction) | stribeck");
  app.add_option("--seed", seed_text, "seed of the sampled plants (0 to 2^64 - 1)")->capture_default_str();
  app.add_option("--trials", trials, "Monte Carlo over this many sampled plants")->capture_default_str();
  app.add_option("--trial", trial, "replay only trial I of --seed (to inspect one Monte Carlo failure)");
  app.add_option("--jobs", jobs, "worker threads for --trials (default: all cores)");
  app.add_option("--torque-limit", torque_limit, "N·m per actuator, 0 for none (default: robot file)");
  app.add_option("--tolerance", tolerance, "final position error allowed (m)")->capture_default_str();
  app.add_option("--hold", hold, "time at the end pose after t_f before judging (s)")->capture_default_str();
  app.add_option("--substeps", substeps, "native RK4 steps per sensing period (default: steps of 0.01 x the tanh smoothing, 0.5 ms at 0.05 rad/s; 1 ms for the exact models)");
  app.add_option("--plant-friction-smoothing", plant_smoothing, "plant's Coulomb sign(qd) = tanh(qd / this) in rad/s, 0 exact (default: robot file's coulomb_smoothing)");
  app.add_option("--encoder-resolution", encoder_resolution, "encoder quantisation (rad per count, 0: ideal)")->capture_default_str();
  app.add_option("--velocity-noise", velocity_noise, "rad/s, sigma of white noise on each measured joint velocity (default 0; realistic 0.01)");
  app.add_option("--friction-compensation", compensation_s, "measured | desired | desired+error | none: the velocity of the law's friction term (default: robot file)");
  app.add_option("--ki", ki, "integral gain of a PID computed torque law, 1/s^3 (default: robot file; 0 = the paper's PD)");
  app.add_option("--integral-limit", integral_limit, "anti-windup clamp of each joint's integral of error, rad·s (default: robot file)");
  app.add_flag("--delay,!--no-delay", delay, "apply each command one control period late (computation delay; --no-delay: not, also under the realistic profile)");
  app.add_flag("--strict", strict, "also require the effort part: no saturation, no torque jump above --max-torque-jump");
  app.add_option("--max-torque-jump", max_jump, "N·m, the largest applied-torque change between control steps the effort part allows (default: not judged)");
  bool tracked_branch = false;
  std::string on_alarm_s;
  app.add_flag("--tracked-branch", tracked_branch, "the law's pose estimate on the crossing monitor's assembly mode instead of the DKM solution nearest the desired pose (docs/monitor.md)");
  bool require_confirmation = false;
  app.add_flag("--require-confirmation", require_confirmation, "a crossing the crossing monitor's dynamic check does not confirm is ambiguous and raises the alarm: no missed graze with ideal encoders, more false alarms (docs/monitor.md)");
  app.add_option("--on-alarm", on_alarm_s, "carry-on (default) | hold: what the host does when the monitor raises its alarm");
  app.add_option("--log", log_path, "write the time series (CSV, one row per sensing period); - for standard output");
  app.add_option("--report", report_path, "write the verdict (YAML); - for standard output");
  app.add_flag("-q,--quiet", quiet, "no verdict line, robot line or progress on stderr");
  bool done = false;
  if (const int code = cli::parse_command_line(app, argc, argv, "fivebar-sim", done); done) return code;

  // --- trajectory, and the robot it records (README "Trajectory metadata") ---
  io::TrajectoryFormat format = io::TrajectoryFormat::csv;
  Result<RecordedTrajectory, io::IoFailure> rec = Result<RecordedTrajectory, io::IoFailure>::success({});
  if (traj_path == "-") {
    const std::string text = cli::read_stdin("trajectory");
    format = io::sniff_trajectory_format(text);
    rec = io::parse_trajectory(text, format, "<stdin>");
  } else {
    rec = io::read_trajectory(traj_path, &format);
    const std::string side = io::sidecar_path(traj_path);
    namespace fs = std::filesystem;
    std::error_code ec;
    // The sidecar where it should be: read when a file; anything else there (a directory, a FIFO, a
    // device) is refused, never skipped for the bundled robot (issue 33).
    const fs::file_status st = fs::status(side, ec);
    if (rec.ok() && format == io::TrajectoryFormat::csv && fs::exists(st) && !fs::is_regular_file(st)) {
      const char* kind = fs::is_directory(st) ? "a directory" : fs::is_fifo(st) ? "a FIFO"
                         : fs::is_character_file(st) || fs::is_block_file(st) ? "a device" : fs::is_socket(st) ? "a socket"
                                                                                                                : "not a regular file";
      throw cli::BadInput{"", side + ": is " + std::string(kind) + " where the sidecar of '" + traj_path +
                                  "' should be (the robot and limits it records); remove it or rename it"};
    }
    if (rec.ok() && format == io::TrajectoryFormat::csv && fs::is_regular_file(st))
      if (const Result<void, io::IoFailure> s =
              io::read_csv_sidecar(side, rec.value, fs::path(traj_path).filename().string());
          !s.ok())
        throw cli::BadInput{"", s.error.message};
  }
  if (!rec.ok()) throw cli::BadInput{"", rec.error.message};
  const bool csv = format == io::TrajectoryFormat::csv;
  std::string robot_source;  // how the robot was chosen, when not by --robot
  if (robot_path.empty() && !rec.value.robot_file.empty() && !rec.value.robot_sha256.empty()) {
    const std::string recorded_in = traj_path == "-" ? "<stdin>" : csv ? io::sidecar_path(traj_path) : traj_path;
    const std::string path = io::resolve_recorded_path(rec.value.robot_file, traj_path == "-" ? "" : recorded_in);
    const std::string fix = "; pass --robot FILE to choose the robot";
    // A relative path is relative to the file that records it, which standard input is not (nor is
    // a robot read from standard input a file): such a replay is on the bundled robot when it is
    // the recorded one by its SHA-256, else refused with the fix (docs/formats.md).
    const bool unresolvable =
        rec.value.robot_file == "-" || (traj_path == "-" && !std::filesystem::path(rec.value.robot_file).is_absolute());
    const Result<std::string, io::IoFailure> bundled = unresolvable ? io::default_robot_path() : Result<std::string, io::IoFailure>::success("");
    const Result<std::string, io::IoFailure> bundled_sha =
        unresolvable && bundled.ok() ? io::file_sha256(bundled.value) : Result<std::string, io::IoFailure>::success("");
    const bool is_bundled = unresolvable && bundled.ok() && bundled_sha.ok() && bundled_sha.value == rec.value.robot_sha256;
    if (unresolvable && !is_bundled)
      throw cli::BadInput{"", recorded_in + (rec.value.robot_file == "-"
                                                 ? " was planned with a robot read from standard input"
                                                 : " records robot file '" + rec.value.robot_file +
                                                       "' relative to a trajectory file, but was read from standard input") +
                                  ", and that robot is not the bundled one (SHA-256 " + rec.value.robot_sha256.substr(0, 12) +
                                  "...)" + fix};
    const Result<std::string, io::IoFailure> sha = is_bundled ? bundled_sha : io::file_sha256(path);
    if (!sha.ok())
      throw cli::BadInput{"", recorded_in + " records robot file '" + rec.value.robot_file + "', which cannot be read (" +
                                         sha.error.message + ")" + fix};
    if (sha.value != rec.value.robot_sha256)
      throw cli::BadInput{"", recorded_in + " records robot file '" + path + "' with SHA-256 " +
                                         rec.value.robot_sha256.substr(0, 12) + "..., but the file now has " +
                                         sha.value.substr(0, 12) + "... (changed since planning)" + fix};
    robot_path = is_bundled ? bundled.value : path;
    robot_source = is_bundled ? "bundled; " + recorded_in + " records '" + rec.value.robot_file + "' with the same SHA-256"
                              : "recorded in " + recorded_in + ", SHA-256 checked";
  } else if (robot_path.empty()) {
    robot_source = "bundled; the trajectory records no robot file";
  }
  Robot robot = cli::load_robot_for(robot_path, mode_s);
  if (mode_s.empty() && !robot_source.empty() && rec.value.working_mode) robot.working_mode = *rec.value.working_mode;
  if (rec.value.limits) robot.limits = *rec.value.limits;  // README "Limits": what the plan was checked against
  cli::apply_limit_options(app, limit_args, robot);
  if (plant_s.empty()) plant_s = trials > 1 || trial >= 0 ? "sampled" : "nominal";
  const Result<PlantSpec, SimError> spec = parse_plant_spec(plant_s);
  if (!spec.ok()) throw cli::bad_input(spec.error);
  PlantProfile profile = spec.value.profile;
  if (app.count("--plant-profile")) {
    const std::optional<PlantProfile> p = parse_plant_profile(profile_s);
    if (!p) throw cli::BadInput{"--plant-profile", "'" + profile_s + "' is not one of ideal, realistic"};
    if (spec.value.profile == PlantProfile::realistic && *p != PlantProfile::realistic)
      throw cli::BadInput{"--plant-profile", "'" + profile_s + "' contradicts --plant " + plant_s};
    profile = *p;
  }
  // The profile first, then every explicit option over it.
  SimOptions o = with_profile(sim_options(robot), profile);
  if (const std::optional<ControllerKind> k = parse_controller_kind(controller_s)) o.law.kind = *k;
  else throw cli::BadInput{"--controller", "'" + controller_s + "' is not one of multi-model, single-model"};
  // A robust design's threshold (README "Robust crossings"), unless the user gives one.
  if (app.count("--cond-threshold")) o.law.cond_threshold = cond_threshold;
  else if (rec.value.cond_threshold && o.law.kind == ControllerKind::multi_model) o.law.cond_threshold = *rec.value.cond_threshold;
  if (app.count("--torque-limit")) {
    if (!(torque_limit >= 0) || !std::isfinite(torque_limit))
      throw cli::BadInput{"--torque-limit", cli::number(torque_limit) + " N·m must be a finite value >= 0 (0: no limit)"};
    o.law.torque_limit = torque_limit == 0 ? INFINITY : torque_limit;
  }
  if (const std::optional<SimEngine> e = parse_sim_engine(engine_s)) o.engine = *e;
  else throw cli::BadInput{"--engine", "'" + engine_s + "' is not one of native, mujoco"};
  if (o.engine == SimEngine::mujoco) o.plant_friction = FrictionModel::coulomb;  // MuJoCo's frictionloss
  if (app.count("--plant-friction")) {
    const std::optional<FrictionModel> m = parse_friction_model(friction_s);
    if (!m) throw cli::BadInput{"--plant-friction", "'" + friction_s + "' is not one of tanh, coulomb, stribeck"};
    o.plant_friction = *m;
  }
  if (app.count("--plant-friction-smoothing")) {
    if (o.plant_friction != FrictionModel::tanh)
      throw cli::BadInput{"--plant-friction-smoothing", "does not apply to --plant-friction " + std::string(to_string(o.plant_friction)) + " (only tanh is smoothed)"};
    o.plant_friction_smoothing = plant_smoothing;
  }
  if (app.count("--friction-compensation")) {
    const std::optional<FrictionCompensation> c = parse_friction_compensation(compensation_s);
    if (!c) throw cli::BadInput{"--friction-compensation", "'" + compensation_s + "' is not one of measured, desired, desired+error, none"};
    o.law.friction_compensation = *c;
  }
  if (app.count("--ki")) o.law.ki = ki;
  if (app.count("--integral-limit")) o.law.integral_limit = integral_limit;
  if (app.count("--velocity-noise")) o.velocity_noise = velocity_noise;
  if (app.count("--max-torque-jump")) o.max_torque_jump = max_jump;
  if (app.count("--encoder-resolution")) o.encoder_resolution = encoder_resolution;
  if (app.count("--delay") || app.count("--no-delay")) o.delay = delay;
  o.tolerance = tolerance, o.hold = hold, o.substeps = substeps;
  o.tracked_branch = tracked_branch;
  o.monitor.require_confirmation = require_confirmation;
  if (app.count("--on-alarm")) {
    const std::optional<AlarmReaction> a = parse_alarm_reaction(on_alarm_s);
    if (!a) throw cli::BadInput{"--on-alarm", "'" + on_alarm_s + "' is not one of carry-on, hold"};
    o.on_alarm = *a;
  }
  o.strict = strict;
  if (const Result<void, SimError> v = validate(o); !v.ok()) throw cli::bad_input(v.error);
  if (trials < 1 || trials > 1000000) throw cli::BadInput{"--trials", std::to_string(trials) + " must be in 1..10^6"};
  if (app.count("--trial") && trial < 0) throw cli::BadInput{"--trial", std::to_string(trial) + " must be >= 0"};
  // The sidecar of a CSV is an input too (its robot and limits), by name or by device and inode
  // (a link, a chain's sidecar, another spelling): an output over it would break the next replay.
  const std::string sidecar = traj_path != "-" && csv ? io::sidecar_path(traj_path) : "";
  cli::refuse_output_over_inputs("--log", log_path, {{"trajectory", traj_path}, {"sidecar", sidecar}, {"--robot", robot_path}});
  cli::refuse_output_over_inputs("--report", report_path,
                                 {{"trajectory", traj_path}, {"sidecar", sidecar}, {"--robot", robot_path}, {"--log", log_path}});
  // Outputs: files or '-' (standard output, for one of them), each the right format by name.
  if (log_path == "-" && report_path == "-")
    throw cli::BadInput{"--report", "'-': standard output already takes --log -; give the report a file name"};
  for (const auto& [option, path, is_csv] : {std::tuple<const char*, const std::string&, bool>{"--log", log_path, true},
                                             {"--report", report_path, false}}) {
    if (path.empty() || path == "-") continue;
    const std::string ext = io::extension_of(path);
    if (is_csv ? (ext == ".yaml" || ext == ".yml") : ext == ".csv")
      throw cli::BadInput{option, "'" + path + "' names a " + ext + " file, but " + option + " writes " + (is_csv ? "CSV" : "YAML")};
    if (const Result<void, io::WriteFailure> c = io::check_output(path); !c.ok()) throw cli::BadInput{option, c.error.message};
  }
  // Options that do not apply (README "Bad input"): a seed or a trial index only picks sampled
  // or box plants; the cond threshold only switches the multi-model law.
  const bool many = spec.value.kind == PlantSpec::Kind::sampled || spec.value.kind == PlantSpec::Kind::box;
  if (!many) {
    if (app.count("--seed")) throw cli::BadInput{"--seed", "does not apply to --plant " + plant_s + " (only sampled and box plants are seeded)"};
    if (app.count("--trial")) throw cli::BadInput{"--trial", "does not apply to --plant " + plant_s + " (trials are sampled or box plants)"};
  }
  if (app.count("--cond-threshold") && o.law.kind == ControllerKind::single_model)
    throw cli::BadInput{"--cond-threshold", "does not apply to --controller single-model (it never switches)"};
  if (trials > 1 && !many)
    throw cli::BadInput{"--trials", std::to_string(trials) + " trials need --plant sampled or box:... (plant '" + plant_s + "' is the same in every trial)"};
  if (trial >= 0 && trials > 1) throw cli::BadInput{"--trial", "replays one trial; it cannot be combined with --trials"};
  jobs = cli::jobs_or_cores(app, jobs);
  const std::uint64_t seed = cli::parse_seed(seed_text);
  if (!log_path.empty() && trials > 1) throw cli::BadInput{"--log", "logs one replay; use --trial I to log trial I of a Monte Carlo"};

  const Result<ReferenceTrajectory, SimError> made = make_reference(robot, rec.value, o.sensing_rate);
  if (!made.ok())
    throw cli::BadInput{made.error.index >= 0 ? where(traj_path == "-" ? "<stdin>" : traj_path, csv, made.error.index)
                                              : traj_path,
                        made.error.message};
  const ReferenceTrajectory& ref = made.value;

  // Both outputs are staged, then committed: a failure in either leaves both old files as they were.
  std::vector<std::pair<const char*, io::StagedFile>> staged;
  auto write = [&](const char* option, const std::string& path, const std::function<void(std::ostream&)>& writer) {
    if (path == "-") {  // standard output, written at once
      if (const Result<void, io::WriteFailure> w = io::write_stream(std::cout, writer); !w.ok())
        cli::throw_stream_failure(option, w.error);
      return;
    }
    Result<io::StagedFile, io::WriteFailure> w = io::stage_file(path, writer);
    if (!w.ok()) throw cli::BadInput{option, w.error.message};
    staged.emplace_back(option, std::move(w.value));
  };
  auto commit = [&] {
    for (auto& [option, f] : staged)
      if (const Result<void, io::WriteFailure> c = f.commit(); !c.ok()) throw cli::BadInput{option, c.error.message};
  };
  if (!quiet && !robot_source.empty())
    std::fprintf(stderr, "fivebar-sim: robot %s from %s (%s)\n", robot.name.c_str(), robot_path.c_str(), robot_source.c_str());
  PlantSpec plant_spec = spec.value;
  plant_spec.profile = profile;  // --plant-profile or --plant realistic+...
  report::SimRunInfo info{FIVEBAR_VERSION, traj_path, robot_path, robot, plant_spec, o, seed, jobs, trial >= 0 ? trial : 0};
  bool validated = false;
  if (trials == 1) {
    const long index = trial >= 0 ? trial : 0;
    const Robot plant = make_plant(robot, spec.value, seed, index);
    std::vector<SimLogRow> rows;
    const Result<SimReport, SimError> run =
        simulate(robot, plant, ref, trial_options(o, seed, index), log_path.empty() ? nullptr : &rows);
    if (!run.ok()) throw cli::bad_input(run.error);
    const SimReport& rep = run.value;
    validated = rep.validated;
    if (!log_path.empty()) write("--log", log_path, [&](std::ostream& os) { report::write_sim_log(os, rows); });
    if (!report_path.empty())
      write("--report", report_path, [&](std::ostream& os) { report::write_sim_report(os, info, &rep, &plant, nullptr); });
    commit();
    if (!quiet) std::fprintf(stderr, "fivebar-sim: %s\n", cli::verdict_line(rep, o).c_str());
  } else {
    cli::ProgressPrinter bar("fivebar-sim", quiet);
    const Result<TrialsSummary, SimError> run =
        run_trials(robot, spec.value, ref, o, trials, seed, jobs, bar.callback<TrialsProgress>([](const TrialsProgress& p) {
          return cli::ProgressText{p.done, p.total, p.seconds, "trials", {std::to_string(p.successes) + " validated"}};
        }));
    bar.finish();
    if (!run.ok()) throw cli::bad_input(run.error);
    const TrialsSummary& t = run.value;
    validated = t.successes == t.trials;
    if (!report_path.empty())
      write("--report", report_path, [&](std::ostream& os) { report::write_sim_report(os, info, nullptr, nullptr, &t); });
    commit();
    if (!quiet) std::fprintf(stderr, "fivebar-sim: %s\n", cli::trials_line(t, jobs).c_str());
  }
  return validated ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("fivebar-sim", [&] { return run(argc, argv); });
}
