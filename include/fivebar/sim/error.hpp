// Why the simulator refuses a replay (Result<T, SimError>, model/result.hpp).
#pragma once

#include <optional>
#include <string_view>

namespace fivebar {

// Why a replay was refused (not a verdict: see SimFailure).
enum class SimError {
  ok,
  bad_option,      // a SimOptions value out of range (validate)
  bad_trajectory,  // the trajectory does not suit the robot (make_reference, sim/reference.hpp)
};
inline const char* to_string(SimError e) {
  return e == SimError::ok ? "ok" : e == SimError::bad_option ? "bad_option" : "bad_trajectory";
}
inline std::optional<SimError> parse_sim_error(std::string_view s) {
  for (SimError e : {SimError::ok, SimError::bad_option, SimError::bad_trajectory})
    if (s == to_string(e)) return e;
  return std::nullopt;
}

}  // namespace fivebar
