// Small helpers shared by the command-line tools: option parsing of "X,Y" pairs, the library's field
// names as the tools' flags, exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <string>
#include <thread>
#include <utility>

#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/numbers.hpp>
#include <fivebar/io/path.hpp>
#include <fivebar/io/robot_file.hpp>
#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/planner/format.hpp>

namespace fivebar::cli {

// 0 ok, 1 simulation not validated, 2 bad input, 3 optimiser failure, 4 internal error, 141
// standard output closed by its reader (128 + SIGPIPE, as the shell's own tools end in `| head`).
enum Exit { kOk = 0, kNotValidated = 1, kBadInput = 2, kSolverFailed = 3, kInternal = 4, kClosedPipe = 141 };

// Thrown for bad command-line values; main() prints it and exits with kBadInput.
struct BadInput {
  std::string input, message;
};

// Thrown when standard output's reader has gone (`| head`): main() ends quietly with kClosedPipe,
// the staged outputs discarded (no temporary left, no file replaced).
struct ClosedPipe {};

// A failed write of standard output as what the tools throw: ClosedPipe for a closed pipe, else
// BadInput naming `option`.
template <class Failure>
[[noreturn]] void throw_stream_failure(const std::string& option, const Failure& f) {
  if (f.kind == io::WriteFailure::closed_pipe) throw ClosedPipe{};
  throw BadInput{option, f.message};
}

// The library's field names (model/result.hpp Error::field) as the tools' flags.
inline constexpr std::pair<const char*, const char*> kFlags[] = {
    {"PlanRequest::start", "--start"},
    {"PlanRequest::singular", "--singular"},
    {"PlanRequest::end", "--end"},
    {"PlanRequest::t_cross", "--t-cross"},
    {"PlanRequest::duration", "--duration"},
    {"PlanRequest::criterion", "--criterion"},
    {"PlanRequest::vanish", "--vanish"},
    {"PlanRequest::degree", "--degree"},
    {"PlanRequest::rest_acceleration", "--rest-acceleration"},
    {"PlanOptions::snap", "--snap"},
    {"PlanOptions::locus_tolerance", "--locus-tolerance"},
    {"PlanOptions::grid_rate", "grid_rate"},
    {"PathCheckOptions::grid_rate", "grid_rate"},
    {"CrossingConditions::null_direction", "null_direction"},
    {"OptimizeOptions::objective", "--optimize"},
    {"OptimizeOptions::solver", "--solver"},
    {"OptimizeOptions::degree", "--degree"},
    {"OptimizeOptions::free_ts", "--free-ts"},
    {"OptimizeOptions::singular_auto", "--singular"},
    {"OptimizeOptions::torque_limit", "--torque-limit"},
    {"OptimizeOptions::max_iter", "--max-iter"},
    {"OptimizeOptions::ipopt_options", "--ipopt-option"},
    {"OptimizeOptions::grid_intervals", "grid_intervals"},
    {"OptimizeOptions::tol", "tol"},
    {"RobustOptions::trials", "--trials"},
    {"RobustOptions::certify_trials", "--certify-trials"},
    {"RobustOptions::certify_seed", "--seed"},  // derived from --seed (no option of its own)
    {"RobustOptions::budget", "--budget"},
    {"RobustOptions::max_evaluations", "--max-evaluations"},
    {"RobustOptions::jobs", "--jobs"},
    {"RobustOptions::plants", "--errors"},
    {"RobustOptions::sigma_min", "--ts-bounds"},
    {"RobustOptions::duration_min", "--duration-bounds"},
    {"RobustOptions::cond_min", "--cond-threshold-bounds"},
    {"RobustOptions::degree", "--degree"},
    {"RobustOptions::singular_auto", "--singular"},
    {"Job::robust", "--optimize"},
    {"Job::rate", "--rate"},
    {"Job::output", "-o"},
    {"Job::robot_file", "--robot"},
    {"Job::sidecar", "--sidecar"},
    {"CtcOptions::kind", "--controller"},
    {"CtcOptions::cond_threshold", "--cond-threshold"},
    {"CtcOptions::torque_limit", "--torque-limit"},
    {"CtcOptions::kp", "--robot"},
    {"CtcOptions::kd", "--robot"},
    {"CtcOptions::coulomb_smoothing", "--robot"},
    {"SimOptions::control_rate", "--robot"},
    {"SimOptions::sensing_rate", "--robot"},
    {"SimOptions::max_cond_b", "--robot"},
    {"SimOptions::tolerance", "--tolerance"},
    {"SimOptions::hold", "--hold"},
    {"SimOptions::log", "--log"},
    {"SimOptions::substeps", "--substeps"},
    {"SimOptions::plant_friction_smoothing", "--plant-friction-smoothing"},
    {"SimOptions::encoder_resolution", "--encoder-resolution"},
    {"SimOptions::velocity_noise", "--velocity-noise"},
    {"SimOptions::plant_friction", "--plant-friction"},
    {"SimOptions::max_torque_jump", "--max-torque-jump"},
    {"CtcOptions::ki", "--ki"},
    {"CtcOptions::integral_limit", "--integral-limit"},
    {"PlantSpec", "--plant"},
    {"WorkspaceOptions::resolution", "--resolution"},
    {"WorkspaceOptions::refine", "--refine"},
};
inline std::string flag_of(const std::string& field) {
  for (const auto& [f, flag] : kFlags)
    if (field == f) return flag;
  return field;
}
// The message with every library field it names replaced by its flag ("pass --snap to ...").
inline std::string with_flags(std::string m) {
  for (const auto& [f, flag] : kFlags)
    for (size_t pos; (pos = m.find(f)) != std::string::npos;) m.replace(pos, std::strlen(f), flag);
  return m;
}
// A library refusal as the tool's BadInput (the field as its flag, or `input` when given).
template <class Kind>
BadInput bad_input(const Error<Kind>& e, const std::string& input = "") {
  return BadInput{input.empty() ? flag_of(e.field) : input, with_flags(e.message)};
}

// A number as messages print it, in its shortest exact form ("1", "0.5", "1e+09", "3600.0001").
inline std::string number(double x) { return shortest(x); }

// Every numeric option reads its value as the files do (io::parse_number, README "Bad input"):
// decimal only (CLI11 alone takes '' as 0 and "0x10" as 16), whole numbers for integer options.
// The value reaches CLI11 rewritten canonically; nan and inf pass, for each option's range check.
inline void read_numbers_strictly(CLI::App& app) {
  const auto strict = [](bool integer) {
    return CLI::Validator(
        [integer](std::string& text) -> std::string {
          double x = 0;
          const io::Parse p = io::parse_number(text, x);
          const std::string shown = "'" + text.substr(0, 40) + (text.size() > 40 ? "...'" : "'");
          if (p == io::Parse::out_of_range) return shown + " is out of range";
          if (p != io::Parse::ok) return shown + " is not a " + (integer ? "whole number" : "decimal number");
          if (!integer) {
            text = std::isnan(x) ? "nan" : std::isinf(x) ? (x > 0 ? "inf" : "-inf") : io::g17(x);
            return "";
          }
          constexpr double kMax = 2147483647.0;  // the tools' integer options are int
          if (!std::isfinite(x) || x != std::floor(x) || text.find_first_of(".eE") != std::string::npos)
            return shown + " is not a whole number";
          if (std::abs(x) > kMax) return shown + " is out of range (at most 2147483647 in magnitude)";
          text = std::to_string(static_cast<long long>(x));
          return "";
        },
        "");
  };
  // A text value is never empty: '' would silently mean "not given" (-o '', --robot '').
  const CLI::Validator not_empty([](std::string& text) { return text.empty() ? std::string("'' is empty") : std::string(); }, "");
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    if (type == "FLOAT") o->transform(strict(false));
    else if (type == "INT" || type == "UINT") o->transform(strict(true));
    else if (type == "TEXT") o->check(not_empty);
  }
}

inline void remove_temporaries_and_die(int s) {
  io::remove_temporaries_now();
  std::signal(s, SIG_DFL);
  std::raise(s);
}

// Parses the command line: 0 to go on, else the exit code (0 after --help or --version; 2 after a
// parse error, printed as "<tool>: error: ..." like every other error).
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* tool, bool& done) {
  done = false;
  read_numbers_strictly(app);
  try {
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::ParseError& e) {
    done = true;
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << tool << ": error: " << io::printable(e.what()) << " (see --help)\n";
    return kBadInput;
  }
}

// --seed S: a whole number from 0 to 2^64 - 1 (no sign, no wrap-around).
inline std::uint64_t parse_seed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), &end, 10) : 0;
  if (!digits || errno == ERANGE)
    throw BadInput{"--seed", "'" + text + "' must be a whole number from 0 to 18446744073709551615"};
  return v;
}

// --jobs J: 1..kMaxJobs when given; all cores when not.
inline constexpr int kMaxJobs = 1024;
inline int jobs_or_cores(const CLI::App& app, int jobs) {
  if (app.count("--jobs") == 0) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (jobs < 1) throw BadInput{"--jobs", std::to_string(jobs) + " must be at least 1 (without --jobs: all cores)"};
  if (jobs > kMaxJobs)  // a typo, not a machine: each thread reserves a stack
    throw BadInput{"--jobs", std::to_string(jobs) + " threads is more than " + std::to_string(kMaxJobs) + " (this machine has " +
                                 std::to_string(std::thread::hardware_concurrency()) + " cores)"};
  return jobs;
}

// "(x, y)" with `digits` significant digits, as messages print a pose.
inline std::string pair_text(const Vec2& v, int digits = 6) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.*g, %.*g)", digits, v.x(), digits, v.y());
  return buf;
}

// Parses "X,Y" (metres). Names the option, the value and the reason on failure.
inline Vec2 parse_pair(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  auto bad = [&](const std::string& why) { throw BadInput{option, "'" + text + "' " + why}; };
  if (comma == std::string::npos) bad("is not a pair X,Y (metres)");
  Vec2 v;
  const std::string parts[2] = {text.substr(0, comma), text.substr(comma + 1)};
  for (int i = 0; i < 2; ++i) {  // read as every number (io::parse_number)
    if (io::parse_number(parts[i], v[i]) != io::Parse::ok) bad("is not a pair X,Y: '" + parts[i] + "' is not a number");
    if (!std::isfinite(v[i])) bad("is not finite");
  }
  return v;
}

// --joint-velocity-limit, --joint-acceleration-limit, --task-speed-limit (README "Limits"):
// overrides of the robot file's `limits`, one value for both joints or V1,V2.
struct LimitArgs {
  std::string joint_velocity, joint_acceleration;
  double task_speed = 0.0;
};
inline void add_limit_options(CLI::App& app, LimitArgs& a) {
  app.add_option("--joint-velocity-limit", a.joint_velocity,
                 "|qd_i| limit (rad/s): V for both joints or V1,V2 (default: the robot file's limits)");
  app.add_option("--joint-acceleration-limit", a.joint_acceleration,
                 "|qdd_i| limit (rad/s²): A for both joints or A1,A2 (default: the robot file's limits)");
  app.add_option("--task-speed-limit", a.task_speed, "end-effector speed limit |v| (m/s; default: the robot file's limits)");
}
inline constexpr const char* kLimitOptions[] = {"--joint-velocity-limit", "--joint-acceleration-limit", "--task-speed-limit"};
// "V" or "V1,V2": positive finite numbers, each within `r` (unit for the messages).
inline std::array<double, 2> parse_limit(const std::string& option, const std::string& text, const Range& r,
                                         const char* unit) {
  const auto comma = text.find(',');
  const std::string parts[2] = {text.substr(0, comma), comma == std::string::npos ? text.substr(0, comma) : text.substr(comma + 1)};
  std::array<double, 2> v{};
  for (int i = 0; i < 2; ++i) {
    if (io::parse_number(parts[i], v[i]) != io::Parse::ok)
      throw BadInput{option, "'" + text + "' is not a limit V or V1,V2 (" + unit + "): '" + parts[i] + "' is not a number"};
    if (const std::string why = outside(r, v[i]); !why.empty() || !std::isfinite(v[i]))
      throw BadInput{option, "'" + parts[i] + "' " + unit + " " + (!std::isfinite(v[i]) ? "must be finite" : why) +
                                 " (a limit is a positive finite number)"};
  }
  return v;
}
inline void apply_limit_options(const CLI::App& app, const LimitArgs& a, Robot& robot) {
  if (app.count("--joint-velocity-limit"))
    robot.limits.joint_velocity = parse_limit("--joint-velocity-limit", a.joint_velocity, ranges::joint_velocity, "rad/s");
  if (app.count("--joint-acceleration-limit"))
    robot.limits.joint_acceleration =
        parse_limit("--joint-acceleration-limit", a.joint_acceleration, ranges::joint_acceleration, "rad/s²");
  if (app.count("--task-speed-limit")) {
    if (const std::string why = outside(ranges::task_speed, a.task_speed); !why.empty() || !std::isfinite(a.task_speed))
      throw BadInput{"--task-speed-limit", number(a.task_speed) + " m/s " + (!std::isfinite(a.task_speed) ? "must be finite" : why) +
                                               " (a limit is a positive finite number)"};
    robot.limits.task_speed = a.task_speed;
  }
}

// Refuses every option given on the command line that is not in `allowed` (long names, e.g.
// "--robot"): "<option>: does not apply to <mode>".
inline void refuse_options_except(const CLI::App& app, std::initializer_list<const char*> allowed, const std::string& mode) {
  for (const CLI::Option* opt : app.get_options()) {
    const std::string name = opt->get_name();
    if (opt->count() == 0 || name.empty()) continue;
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) == allowed.end())
      throw BadInput{name, "does not apply to " + mode};
  }
}

inline int report(const std::string& tool, const std::string& input, const std::string& message, int code) {
  // One printable line: control characters from a file or an argument are shown escaped (\n, \x1b).
  std::cerr << tool << ": error: " << io::printable((input.empty() ? "" : input + ": ") + message) << "\n";
  return code;
}

// Refuses an output that would be written over an input: the same file by device and inode (links
// and other spellings of one file count), or the same name. `inputs`: {option, path}.
inline void refuse_output_over_inputs(const std::string& option, const std::string& out,
                                      std::initializer_list<std::pair<const char*, std::string>> inputs) {
  if (out.empty() || out == "-") return;
  for (const auto& [name, in] : inputs) {
    if (in.empty() || in == "-") continue;
    const bool same_name = std::filesystem::path(out).lexically_normal() == std::filesystem::path(in).lexically_normal();
    if (same_name || io::same_file(out, in))
      throw BadInput{option, "'" + out + "' is the " + name + " file" + (same_name ? "" : " '" + in + "'") +
                                 "; refusing to write over an input"};
  }
}

// The robot file at `path` (empty: the bundled one, whose path is returned in `path`), with the
// --working-mode override `mode` when not empty.
// Standard input as text, for the one option of a run that reads '-' (README "Usage").
inline std::string read_stdin(const char* option) {
  static const char* taken = nullptr;
  if (taken) throw BadInput{option, "'-': standard input is already read by " + std::string(taken)};
  taken = option;
  std::string text{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
  if (std::cin.bad()) throw BadInput{option, "'-': reading standard input failed"};
  return text;
}

// The robot read from standard input (--robot -), kept for its hash (README "Trajectory metadata").
inline std::string& stdin_robot_text() {
  static std::string text;
  return text;
}

inline Robot load_robot_for(std::string& path, const std::string& mode) {
  if (path.empty()) {
    const Result<std::string, io::IoFailure> found = io::default_robot_path();
    if (!found.ok()) throw BadInput{"--robot", found.error.message};
    path = found.value;
  }
  if (path == "-") stdin_robot_text() = read_stdin("--robot");
  Result<Robot, io::IoFailure> robot = path == "-" ? io::parse_robot(stdin_robot_text(), "<stdin>") : io::load_robot(path);
  if (!robot.ok()) throw BadInput{"--robot", robot.error.message};
  if (!mode.empty()) {
    const auto m = parse_working_mode(mode);
    if (!m) throw BadInput{"--working-mode", "'" + mode + "' is not one of elbows-out, elbows-in, +-, -+, ++, --"};
    robot.value.working_mode = *m;
  }
  return robot.value;
}

// main() of the tools: runs `run` and maps what it throws to messages and exit codes (BadInput is
// exit 2; anything else is internal).
template <class Run>
int guarded_main(const char* tool, Run run) {
  // A closed pipe ends the run quietly with exit 141, its temporaries removed (not a death by
  // SIGPIPE in the middle of a rename, nor a "Broken pipe" error); an
  // interrupted run removes its temporaries, then dies of its signal (exit 130/143). The batch
  // installs its own handlers (it finishes the problems in flight).
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGINT, remove_temporaries_and_die);
  std::signal(SIGTERM, remove_temporaries_and_die);
  try {
    return run();
  } catch (const ClosedPipe&) {
    io::remove_temporaries_now();
    return kClosedPipe;
  } catch (const BadInput& e) {
    return report(tool, e.input, e.message, kBadInput);
  } catch (const std::exception& e) {
    return report(tool, "", std::string("internal error: ") + e.what(), kInternal);
  }
}

}  // namespace fivebar::cli
