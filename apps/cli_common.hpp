// Small helpers shared by the command-line tools: option parsing of "X,Y" pairs, exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstdlib>
#include <iostream>
#include <string>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/model/kinematics.hpp>

namespace fivebar::cli {

// 0 ok, 1 simulation not validated, 2 bad input, 3 optimiser failure, 4 internal error.
enum Exit { kOk = 0, kNotValidated = 1, kBadInput = 2, kSolverFailed = 3, kInternal = 4 };

// Thrown for bad command-line values; main() prints it and exits with kBadInput.
struct BadInput {
  std::string input, message;
};

// Parses "X,Y" (metres). Names the option, the value and the reason on failure.
inline Vec2 parse_pair(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  auto bad = [&](const std::string& why) { throw BadInput{option, "'" + text + "' " + why}; };
  if (comma == std::string::npos) bad("is not a pair X,Y (metres)");
  Vec2 v;
  const std::string parts[2] = {text.substr(0, comma), text.substr(comma + 1)};
  for (int i = 0; i < 2; ++i) {
    const char* s = parts[i].c_str();
    char* end = nullptr;
    v[i] = std::strtod(s, &end);
    if (parts[i].empty() || end == s || *end != '\0') bad("is not a pair X,Y: '" + parts[i] + "' is not a number");
    if (!std::isfinite(v[i])) bad("is not finite");
  }
  return v;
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
  std::cerr << tool << ": error: " << (input.empty() ? "" : input + ": ") << message << "\n";
  return code;
}

// The robot file at `path` (empty: the bundled one, whose path is returned in `path`), with the
// --working-mode override `mode` when not empty.
inline Robot load_robot_for(std::string& path, const std::string& mode) {
  if (path.empty()) path = io::default_robot_path();
  Robot robot = io::load_robot(path);
  if (!mode.empty()) {
    const auto m = parse_working_mode(mode);
    if (!m) throw BadInput{"--working-mode", "'" + mode + "' is not one of elbows-out, elbows-in, +-, -+, ++, --"};
    robot.working_mode = *m;
  }
  return robot;
}

// main() of the tools: runs `run` and maps what it throws to messages and exit codes (robot file
// and trajectory file errors name `output_option` / --robot; anything else is internal).
template <class Run>
int guarded_main(const char* tool, const char* file_option, Run run) {
  try {
    return run();
  } catch (const BadInput& e) {
    return report(tool, e.input, e.message, kBadInput);
  } catch (const io::RobotFileError& e) {
    return report(tool, "--robot", e.what(), kBadInput);
  } catch (const io::TrajectoryFileError& e) {
    return report(tool, file_option, e.what(), kBadInput);
  } catch (const std::exception& e) {
    return report(tool, "", std::string("internal error: ") + e.what(), kInternal);
  }
}

}  // namespace fivebar::cli
