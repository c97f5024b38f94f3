// Built without MuJoCo (FIVEBAR_WITH_MUJOCO=OFF): the factory refuses, saying so.
#include <fivebar/sim/mujoco.hpp>

namespace fivebar {

Result<std::unique_ptr<PlantEngine>, SimError> make_mujoco_engine(const Robot&, const MujocoOptions& options) {
  if (Result<void, SimError> v = validate(options); !v.ok()) return Result<std::unique_ptr<PlantEngine>, SimError>::failure(v.error);
  return Result<std::unique_ptr<PlantEngine>, SimError>::failure(
      SimError::bad_option, "engine",
      "mujoco: this build has no MuJoCo engine (FIVEBAR_WITH_MUJOCO=OFF; install libmujoco-dev and libqhull-dev, "
      "scripts/setup.sh, and reconfigure)");
}

}  // namespace fivebar
