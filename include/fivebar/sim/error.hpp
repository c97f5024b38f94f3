// Why the simulator refuses a replay (Result<T, SimError>, model/result.hpp).
#pragma once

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

}  // namespace fivebar
