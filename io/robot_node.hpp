// io-private: the robot file reader at the level of a YAML node, for the readers that embed a robot.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include <fivebar/model/robot.hpp>

namespace fivebar::io {

// The robot a trajectory YAML records (YamlOut::robot) at `n`, read by the robot file reader with
// its keys, ranges and checks (README "Robot files"), but plain numbers for the entries (no
// precision or uncertainty) and a `file` key. Keys are named under `prefix` ("robot.geometry.a").
// Throws FileError "<path>:<line>: <key>: <reason>".
Robot read_embedded_robot(const std::string& path, const YAML::Node& n, const std::string& prefix);
// A `limits` map (README "Limits") at `n`, as the robot file reads it; keys under `prefix`.
Limits read_limits(const std::string& path, const YAML::Node& n, const std::string& prefix);

}  // namespace fivebar::io
