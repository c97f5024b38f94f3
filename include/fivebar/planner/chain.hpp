// Chains of crossings (issue 17, docs/chains.md): several Type 2 crossings in one motion, as a
// sequence of single-crossing segments, each planned by plan() (planner/plan.hpp). Waypoints
// start, via_1 ... via_{n-1}, end alternate with crossing points P_1 ... P_n: segment k goes from
// waypoint k-1 through P_k to waypoint k. Every segment is at rest (ẋ = 0, and ẍ = 0 with
// rest_acceleration) at both ends, so a via is a stop and the joins are C² (w_p = m3 ẍ = 0 there).
#pragma once

#include <vector>

#include <fivebar/planner/plan.hpp>

namespace fivebar {

struct ChainRequest {
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();  // m, at rest
  std::vector<Vec2> singular;   // P_1 ... P_n on the Type 2 locus, in path order (n ≥ 1)
  std::vector<Vec2> via;        // the n - 1 stops between crossings
  std::vector<double> via_time; // s from the start, increasing in (0, duration); empty: equal segments
  std::vector<double> t_cross;  // s from the start, one inside each segment; empty: each segment's middle
  double duration = 1.0;        // s, the whole chain
  Criterion criterion = Criterion::wp_zero;
  int vanish = 2;
  int degree = 0;               // 0: the planner's default
  bool rest_acceleration = true;  // false: the paper's ends, C¹ joins only (ẍ jumps at a via)
};

struct ChainPlan {
  std::vector<Plan> segments;     // segment k in its own time, 0 ≤ t ≤ its duration
  std::vector<double> t0;         // s, when segment k starts (t0[0] = 0)
  std::vector<int> assembly;      // the planned assembly signs of start, via_1, ..., end (n + 1)
  double tf = 0.0;                // s, the whole chain (ChainRequest::duration)
  double duration() const { return tf; }
  std::vector<double> crossing_times() const;  // s from the start, one per segment
  // The segment that holds t (the later one at a join; clamped to the first and last).
  int segment_at(double t) const;
};

// Range and size rules of a chain request (bad_input): finite poses, ≥ 1 crossing point, exactly
// one via fewer than crossings, via_time empty or one per via and increasing in (0, duration),
// t_cross empty or one per crossing inside its segment, duration in (0, 3600] s. Field
// "ChainRequest::via" etc., index the element at fault.
Result<void, PlanFailure> validate(const ChainRequest& request);

// The segment requests of a chain (waypoints, times relative to each segment) without planning.
// Requires validate(request).
std::vector<PlanRequest> segment_requests(const ChainRequest& request);

// Checks the waypoints (reachable, clear of Type 1: cond(B) ≤ max_cond_b, off the locus, assembly
// signs alternating so that each segment crosses once), then plans each segment with plan() (the
// path checker checks robot.limits too). A refusal names the chain's input (field, index) and the
// segment; times in a segment's path-checker message are from that segment's start. On
// validation_failed, value holds the segments planned so far and the refused one last.
Result<ChainPlan, PlanFailure> plan_chain(const Robot& robot, const ChainRequest& request,
                                          const PlanOptions& options = {});

// Samples at k / rate for k = 0, 1, ... over the whole chain (k and t continuous across joins, one
// row at a join that falls on the grid), plus a last row at the duration when it is off the grid.
// False if any sample failed (never on a plan_chain result).
bool sample_chain(const Robot& robot, const ChainPlan& chain, double rate, std::vector<Sample>& out);

}  // namespace fivebar
