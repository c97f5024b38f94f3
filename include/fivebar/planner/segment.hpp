// Where the straight segment between two poses meets the Type 2 locus: the crossing point the
// planner takes when none is given (README "Choosing the crossing point"), and the generator's.
#pragma once

#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/planner/failure.hpp>

namespace fivebar {

struct SegmentCrossings {
  bool inside = true;      // the segment stays in the workspace of the working mode
  Vec2 leaves_at = Vec2::Zero();  // the first scan point outside it, when !inside
  std::vector<double> s;   // fractions along start -> end where det A changes sign (bisected to 1e-15)
  std::vector<Vec2> points;  // the locus points there (nearest_locus_point of each)
};

// Scans det A at `scan` + 1 evenly spaced points of start -> end, then bisects each sign change.
// Two meetings closer than 1/scan of the segment can cancel; the planner's path check still sees
// every crossing of the planned path.
SegmentCrossings segment_crossings(const Robot& robot, const Vec2& start, const Vec2& end, int scan = 1024);

// The crossing point when none is given: the one meeting of the segment with the locus. Refused
// (bad_input, field "PlanRequest::singular") when it meets it an even number of times (same assembly
// mode), more than once, or leaves the workspace, with the meetings or the exit point. `fraction`,
// if given, receives where along the segment it lies.
Result<Vec2, PlanFailure> segment_crossing_point(const Robot& robot, const Vec2& start, const Vec2& end,
                                                 double* fraction = nullptr);

}  // namespace fivebar
