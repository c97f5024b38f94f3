// Robot files (YAML, see data/fivebar_ifma.yaml; README "Robot files"): strict loading and
// validation, and lookup of the bundled data files.
#pragma once

#include <cstddef>
#include <string>

#include <fivebar/io/error.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>

namespace fivebar::io {

// A robot file is a few kB; a larger one is refused before it is parsed.
inline constexpr size_t kMaxRobotFileBytes = 1 << 20;

// Loads and validates a robot file: every required key present, no unknown keys, numbers finite
// and in range, a known working mode, a geometry that can close. The message reads
// "<path>:<line>: <dotted.key>: <reason>"; the field is the dotted key.
Result<Robot, IoFailure> load_robot(const std::string& path);
// The same from text (a robot file's contents), `name` standing for the path in messages.
Result<Robot, IoFailure> parse_robot(const std::string& text, const std::string& name = "<text>");

// Path of a bundled data file (e.g. "fivebar_ifma.yaml"). Looks in, in order: $FIVEBAR_DATA_DIR,
// <dir of the running executable>/../share/fivebar-plan, the install data dir, the source data
// dir. The first existing file, or cannot_open listing the places tried.
Result<std::string, IoFailure> find_data_file(const std::string& name);

// find_data_file("fivebar_ifma.yaml").
Result<std::string, IoFailure> default_robot_path();

}  // namespace fivebar::io
