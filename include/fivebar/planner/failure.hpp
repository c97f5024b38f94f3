// Why the planner refuses a request (Result<T, PlanFailure>, model/result.hpp).
#pragma once

#include <optional>
#include <string_view>

namespace fivebar {

enum class PlanFailure {
  ok,
  bad_input,           // malformed or non-finite numbers, inconsistent options
  unreachable,         // a pose outside the working mode's workspace
  off_locus,           // the singular point is not on the Type 2 locus (or too close to Type 1)
  same_assembly_mode,  // start and end do not lie on opposite sides of the locus
  ill_posed,           // the polynomial conditions have no unique solution
  validation_failed,   // the solved path breaks a check of the path checker (planner/check.hpp)
};

inline const char* to_string(PlanFailure f) {
  switch (f) {
    case PlanFailure::ok: return "ok";
    case PlanFailure::bad_input: return "bad_input";
    case PlanFailure::unreachable: return "unreachable";
    case PlanFailure::off_locus: return "off_locus";
    case PlanFailure::same_assembly_mode: return "same_assembly_mode";
    case PlanFailure::ill_posed: return "ill_posed";
    case PlanFailure::validation_failed: return "validation_failed";
  }
  return "?";
}

inline std::optional<PlanFailure> parse_plan_failure(std::string_view s) {
  for (PlanFailure f : {PlanFailure::ok, PlanFailure::bad_input, PlanFailure::unreachable, PlanFailure::off_locus,
                        PlanFailure::same_assembly_mode, PlanFailure::ill_posed, PlanFailure::validation_failed})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

}  // namespace fivebar
