// Robot files (YAML, see data/fivebar_ifma.yaml): strict loading and validation, and lookup of the
// bundled data files.
#pragma once

#include <stdexcept>
#include <string>

#include <fivebar/model/robot.hpp>

namespace fivebar::io {

// Any problem with a robot file or a data-file lookup. what() reads
// "<path>:<line>: <dotted.key>: <reason>" (":<line>" and the key are left out when unknown).
struct RobotFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Loads and validates a robot file: every required key present, no unknown keys, numbers finite
// and in range, a known working mode, a geometry that can close. Throws RobotFileError.
Robot load_robot(const std::string& path);

// Path of a bundled data file (e.g. "fivebar_ifma.yaml"). Looks in, in order: $FIVEBAR_DATA_DIR,
// <dir of the running executable>/../share/fivebar-plan, the install data dir, the source data
// dir. Returns the first existing file; throws RobotFileError listing the places tried.
std::string find_data_file(const std::string& name);

// find_data_file("fivebar_ifma.yaml").
std::string default_robot_path();

}  // namespace fivebar::io
