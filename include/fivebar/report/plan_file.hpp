// The trajectory YAML of a plan (README "YAML output"): io's trajectory document with the plan's
// `request` and `check` blocks and, for an optimised plan, the `optimization` block (README
// "Optimised crossings"), and the trajectory CSV.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/io/yaml_out.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/problems/optimize.hpp>

namespace fivebar::report {

// request: {start, singular, singular_snapped_by, end, t_cross, duration, criterion, vanish, degree,
// rest_acceleration}.
void emit_request(io::YamlOut& y, const Plan& plan);
// check: {crossings, crossing_time, min_margin, max_cond_b, time_reduced}.
void emit_check(io::YamlOut& y, const PathCheck& check);
// optimization: {problem, solver, options, summary}. with_timing = false leaves out the wall time,
// so that batch outputs are byte-identical between runs.
void emit_optimization(io::YamlOut& y, const problems::OptimizeSummary& summary, bool with_timing);

// The whole trajectory YAML of `plan` sampled as `samples`; `optimization` may be null; `more`
// adds the blocks of layers above (the pipeline's robustness record) after this layer's, in each slot.
void write_plan_yaml(std::ostream& os, const io::TrajectoryYamlMeta& meta, const Plan& plan,
                     const std::vector<Sample>& samples, const problems::OptimizeSummary* optimization = nullptr,
                     bool with_timing = true, const io::YamlBlocks& more = {});

}  // namespace fivebar::report
