// The Type 2 locus of a working mode, as curves, and the nearest locus point to a pose.
#pragma once

#include <vector>

#include <fivebar/model/kinematics.hpp>

namespace fivebar {

// A locus point is fixed by q1 and a branch: distal links extended (|BD| = l2 + l3) or folded
// (|BD| = |l2 - l3|), and which of the two elbows D on the circle around E.
struct LocusBranch {
  bool folded = false;
  int side = +1;
};
// The singular configuration of a branch at q1, if it exists and belongs to `mode`.
bool locus_pose(const Geometry& g, WorkingMode mode, LocusBranch br, double q1, Pose& out);

struct LocusCurve {
  std::vector<Vec2> points;  // ordered along the curve
  bool closed = false;       // the last point connects back to the first
};
// Every Type 2 curve of the working mode in the task space. `samples` per branch over q1 ∈ [-π, π).
std::vector<LocusCurve> type2_locus(const Geometry& g, WorkingMode mode, int samples = 2048);

struct NearestLocusPoint {
  bool found = false;      // false: the working mode has no Type 2 configuration
  double distance = 0.0;   // m
  Pose pose;               // singular configuration at the nearest point (pose.c)
};
// Nearest point of the locus to p (accurate to ~1e-12 m). A local search from p's own q1 runs
// first; a global scan of all branches runs when the local one finds nothing within local_radius.
NearestLocusPoint nearest_locus_point(const Geometry& g, WorkingMode mode, const Vec2& p,
                                      double local_radius = 1e-3);

}  // namespace fivebar
