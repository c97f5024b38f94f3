// The pipeline's failure kinds (README "Batch summary"), shared by pipeline.hpp and robust.hpp.
#pragma once

#include <optional>
#include <string_view>

namespace fivebar::pipeline {

// Why a job stopped: the planner's refusals by name, then the optimiser's and the output's. These
// are the batch summary's status words (README "Batch summary").
enum class Failure {
  ok,
  bad_input,
  unreachable,
  off_locus,
  same_assembly_mode,
  ill_posed,
  validation_failed,
  solver_failed,   // the optimiser found no optimum meeting every limit
  write_failed,    // the output could not be written
  internal_error,  // sampling failed on a checked path (a defect)
};
const char* to_string(Failure f);
std::optional<Failure> parse_failure(std::string_view s);

}  // namespace fivebar::pipeline
