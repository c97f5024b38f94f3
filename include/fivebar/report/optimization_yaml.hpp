// The "optimization" block of a trajectory YAML (README "Optimised crossings"): the problem, the
// solver, its options and the summary of problems::optimize().
#pragma once

#include <string>

#include <fivebar/problems/optimize.hpp>

namespace fivebar::io {

// A YAML mapping {optimization: ...} to pass to write_yaml. with_timing = false leaves out the
// wall time, so that batch outputs are byte-identical between runs.
std::string optimization_yaml(const problems::OptimizeSummary& s, bool with_timing);

}  // namespace fivebar::io
