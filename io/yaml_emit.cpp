#include "io/yaml_emit.hpp"

#include <charconv>
#include <cmath>

namespace fivebar::io {

std::string g17(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return g17(x);
}

void key_num(YAML::Emitter& e, const char* key, double x) { e << YAML::Key << key << YAML::Value << yaml_number(x); }

void key_vec(YAML::Emitter& e, const char* key, const Vec2& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << yaml_number(v.x()) << yaml_number(v.y())
    << YAML::EndSeq;
}

void emit_robot(YAML::Emitter& e, const char* key, const std::string& file, const Robot& rb) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "file" << YAML::Value << file;
  e << YAML::Key << "name" << YAML::Value << rb.name;
  e << YAML::Key << "geometry" << YAML::Value << YAML::BeginMap;
  key_num(e, "a", rb.geometry.a);
  key_num(e, "l1", rb.geometry.l1);
  key_num(e, "l2", rb.geometry.l2);
  key_num(e, "l3", rb.geometry.l3);
  key_num(e, "l4", rb.geometry.l4);
  e << YAML::EndMap;
  e << YAML::Key << "working_mode" << YAML::Value << to_string(rb.working_mode);
  e << YAML::Key << "dynamics" << YAML::Value << YAML::BeginMap;
  key_num(e, "m3", rb.dynamics.m3);
  key_num(e, "zz1", rb.dynamics.zz1);
  key_num(e, "zz2", rb.dynamics.zz2);
  key_num(e, "fs1", rb.dynamics.fs1);
  key_num(e, "fs2", rb.dynamics.fs2);
  key_num(e, "fv1", rb.dynamics.fv1);
  key_num(e, "fv2", rb.dynamics.fv2);
  e << YAML::EndMap;
  const ControlParams& c = rb.control;
  e << YAML::Key << "control" << YAML::Value << YAML::BeginMap;
  key_num(e, "kp", c.kp);
  key_num(e, "kd", c.kd);
  key_num(e, "control_rate", c.control_rate);
  key_num(e, "sensing_rate", c.sensing_rate);
  key_num(e, "cond_threshold", c.cond_threshold);
  key_num(e, "torque_limit", c.torque_limit);
  key_num(e, "max_cond_b", c.max_cond_b);
  key_num(e, "coulomb_smoothing", c.coulomb_smoothing);
  e << YAML::EndMap;
  e << YAML::EndMap;
}

}  // namespace fivebar::io
