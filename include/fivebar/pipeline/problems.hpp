// Batch problems (README "Problem files"): the records of a problem file (io/problem_file.hpp)
// turned into planner requests and optimiser options, each checked by the planner's and the
// optimiser's own validate(), a refusal mapped back to the file, line and key.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <fivebar/io/error.hpp>
#include <fivebar/io/problem_file.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/pipeline/pipeline.hpp>
#include <fivebar/planner/chain.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/problems/optimize.hpp>

namespace fivebar::pipeline {

struct BatchProblem {
  std::string id;              // names the output file (io::ProblemRecord::id)
  int line = 0;                // line of the problem in its file
  PlanRequest request;
  PlanOptions plan_options;    // snap, locus_tolerance
  bool singular_auto = false;  // "singular: auto" (chosen along the locus by the optimiser)
  bool singular_segment = false;  // none given: where start -> end meets the locus (resolve_segment_points)
  double rate = 0.0;           // output rate (Hz); 0: the robot's control rate
  // A chain of crossings (io::ProblemRecord::chain, docs/chains.md): run by run_chain, not run.
  // `request` then holds what the summary row shows: start, end, the first crossing point and
  // its time, and the chain's duration (without one, 1 s per crossing, as on the command line).
  bool chain = false;
  ChainRequest chain_request;
  bool optimize = false;       // "optimize: <objective>" given
  problems::OptimizeOptions optimize_options;  // objective, solver, torque_limit, free_ts, max_iter
  // joint_velocity_limit, joint_acceleration_limit (both joints), task_speed_limit: over the
  // robot's limits for this problem (README "Limits"); NaN when not given.
  double joint_velocity_limit = NAN, joint_acceleration_limit = NAN, task_speed_limit = NAN;
  // The robot this problem is planned for: `robot` with the limits above.
  Robot robot_for(const Robot& robot) const;
  // A value of this problem that the planner's, the optimiser's or the job's validate() refuses
  // (or an unknown name): the batch reports it as the problem's bad_input row and goes on. The
  // field is the problem-file key; the message names it ("t_cross: 1.5 s must lie strictly between
  // 0 and the duration 1 s", "defaults.vanish: 9 must be 0..6" for a file-wide default).
  Error<Failure> refusal;
};

// Reads a problem file and checks every problem. Fails only on the file's format (io's syntax,
// keys, types, ids); a refused value refuses its problem alone (BatchProblem::refusal).
Result<std::vector<BatchProblem>, io::IoFailure> load_problems(const std::string& path);
// The same from text (standard input): CSV when the first line starts with "id,", else YAML.
Result<std::vector<BatchProblem>, io::IoFailure> parse_problems(const std::string& text, const std::string& name);

// Fills the crossing point of every problem that gives none (planner's segment_crossing_point), or
// refuses that problem alone with the reason (README "Problem files").
void resolve_segment_points(const Robot& robot, std::vector<BatchProblem>& problems);

// The problem-file records of problems (id, poses, t_cross, duration; a chain: its points, vias
// and time lists, duration), for --generate and the round-trip test.
std::vector<io::ProblemRecord> records_of(const std::vector<BatchProblem>& problems);  // chains with their lists

// How a problem file names a library field ("PlanRequest::t_cross" -> "t_cross"), and the message
// with every field it names so replaced.
std::string problem_key_of(const std::string& field);
std::string with_problem_keys(std::string message);
// A chain's refusal (plan_chain, validate(ChainRequest)) as "<key>[<index>]: <message>": the
// problem-file key ("via", "via_time", "t_cross", "singular", ...) and, for a list, the 0-based
// index of the element at fault, as the file's own error messages name it.
std::string chain_message(const Error<Failure>& e);

}  // namespace fivebar::pipeline
