// Number and point formatting for the messages of the planner and the optimiser.
#pragma once

#include <cstdio>
#include <string>

#include <fivebar/model/kinematics.hpp>

namespace fivebar {

// printf-style formatting of one number ("%.4f s" etc.).
inline std::string fmt(const char* f, double a) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
// "(x, y)" with 6 significant digits.
inline std::string point(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

}  // namespace fivebar
