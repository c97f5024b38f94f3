// Small helpers shared by the command-line tools: option parsing of "X,Y" pairs, exit codes.
#pragma once

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "model/kinematics.hpp"

namespace fivebar::cli {

// 1 is reserved for the simulator's "not validated"; 3: the optimiser failed or the problem is infeasible.
enum Exit { kOk = 0, kBadInput = 2, kSolverFailed = 3, kInternal = 4 };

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

inline int report(const std::string& tool, const std::string& input, const std::string& message, int code) {
  std::cerr << tool << ": error: " << (input.empty() ? "" : input + ": ") << message << "\n";
  return code;
}

}  // namespace fivebar::cli
