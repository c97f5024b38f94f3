// Number, point and reach formatting of the messages of the planner and of the layers above it
// (the optimiser): one wording for "unreachable by how much", "(x, y)" and numbers.
#pragma once

#include <charconv>
#include <cmath>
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
// The shortest text that reads back as x: 3600.0001, 1e+09, 0.5.
inline std::string shortest(double x) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
// "(x, y)" with 6 significant digits.
inline std::string point(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

// "unreachable" message with the leg and by how much (mm).
inline std::string reach_message(const Geometry& g, WorkingMode mode, const Vec2& c, const IkmResult& r) {
  const bool leg1 = r.leg == 1;
  const Vec2 pivot = leg1 ? joint_a(g) : joint_e(g);
  const double lp = leg1 ? g.l1 : g.l4, ld = leg1 ? g.l2 : g.l3;
  const char* name = leg1 ? "A" : "E";
  // hypot: |C - A| of a pose at 1e300 m is 1e300, not inf; far-off lengths in %g.
  const double dist = std::hypot(c.x() - pivot.x(), c.y() - pivot.y());
  const double by = r.status == Reach::too_far ? dist - (lp + ld) : std::abs(lp - ld) - dist;
  std::string m = point(c) + " is unreachable in working mode " + to_string(mode) + ": |C - " + name + "| = " +
                  fmt(dist < 1e4 ? "%.5f" : "%.6g", dist) + " m ";
  if (r.status == Reach::too_far)
    m += "> l" + std::string(leg1 ? "1 + l2" : "4 + l3") + " = " + fmt("%.5f", lp + ld) + " m, ";
  else
    m += "< |l" + std::string(leg1 ? "1 - l2" : "4 - l3") + "| = " + fmt("%.5f", std::abs(lp - ld)) + " m, ";
  m += "out of reach by " + fmt(by < 1e4 ? "%.3f" : "%.6g", by * 1e3) + " mm (leg " + std::to_string(r.leg) + ")";
  return m;
}

}  // namespace fivebar
