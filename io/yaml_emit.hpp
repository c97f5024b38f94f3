// Number formatting and YAML emitting shared by the writers in io/ (trajectory, simulation report).
#pragma once

#include <string>
#include <yaml-cpp/yaml.h>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>

namespace fivebar::io {

// %.17g, independent of the C and C++ locales: doubles round-trip bit-exactly.
std::string g17(double x);
// g17, with the YAML 1.2 spellings .nan, .inf, -.inf for non-finite values.
std::string yaml_number(double x);
void key_num(YAML::Emitter& e, const char* key, double x);
void key_vec(YAML::Emitter& e, const char* key, const Vec2& v);
// robot: {file, name, geometry, working_mode, dynamics, control}.
void emit_robot(YAML::Emitter& e, const char* key, const std::string& file, const Robot& robot);

}  // namespace fivebar::io
