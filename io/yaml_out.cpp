#include <fivebar/io/yaml_out.hpp>

#include <yaml-cpp/yaml.h>

#include "io/text.hpp"
#include "io/yaml_out_access.hpp"

namespace fivebar::io {

YamlOut::YamlOut() : own_(std::make_unique<YAML::Emitter>()), e_(own_.get()) {}
YamlOut::YamlOut(YAML::Emitter& e) : e_(&e) {}
YamlOut::~YamlOut() = default;

YamlOut& YamlOut::begin_map(Style s) {
  if (s == Style::flow) *e_ << YAML::Flow;
  *e_ << YAML::BeginMap;
  return *this;
}
YamlOut& YamlOut::end_map() {
  *e_ << YAML::EndMap;
  return *this;
}
YamlOut& YamlOut::begin_seq(Style s) {
  if (s == Style::flow) *e_ << YAML::Flow;
  *e_ << YAML::BeginSeq;
  return *this;
}
YamlOut& YamlOut::end_seq() {
  *e_ << YAML::EndSeq;
  return *this;
}
YamlOut& YamlOut::key(const char* k) {
  *e_ << YAML::Key << k << YAML::Value;
  return *this;
}
YamlOut& YamlOut::key(const std::string& k) {
  *e_ << YAML::Key << k << YAML::Value;
  return *this;
}
YamlOut& YamlOut::value(const std::string& s) {
  *e_ << s;
  return *this;
}
YamlOut& YamlOut::value(const char* s) {
  *e_ << s;
  return *this;
}
YamlOut& YamlOut::quoted(const std::string& s) {
  *e_ << YAML::DoubleQuoted << s;
  return *this;
}
YamlOut& YamlOut::value(bool b) {
  *e_ << b;
  return *this;
}
YamlOut& YamlOut::value(int i) {
  *e_ << i;
  return *this;
}
YamlOut& YamlOut::value(long i) {
  *e_ << i;
  return *this;
}
YamlOut& YamlOut::value(unsigned long i) {
  *e_ << i;
  return *this;
}
YamlOut& YamlOut::value(unsigned long long i) {
  *e_ << i;
  return *this;
}
YamlOut& YamlOut::number(double x) {
  *e_ << yaml_number(x);
  return *this;
}
YamlOut& YamlOut::comment(const std::string& text) {
  *e_ << YAML::Comment(text);
  return *this;
}

YamlOut& YamlOut::vec(const char* k, const Vec2& v) {
  key(k).begin_seq(Style::flow).number(v.x()).number(v.y()).end_seq();
  return *this;
}

YamlOut& YamlOut::robot(const char* k, const std::string& file, const Robot& rb, const std::string& sha256) {
  key(k).begin_map();
  key("file").value(file);
  if (!sha256.empty()) key("sha256").value(sha256);
  key("name").value(rb.name);
  key("geometry").begin_map();
  num("a", rb.geometry.a).num("l1", rb.geometry.l1).num("l2", rb.geometry.l2).num("l3", rb.geometry.l3);
  num("l4", rb.geometry.l4);
  end_map();
  key("working_mode").value(to_string(rb.working_mode));
  key("dynamics").begin_map();
  const DynamicParams& d = rb.dynamics;
  num("m3", d.m3).num("zz1", d.zz1).num("zz2", d.zz2).num("fs1", d.fs1).num("fs2", d.fs2).num("fv1", d.fv1);
  num("fv2", d.fv2);
  end_map();
  const ControlParams& c = rb.control;
  key("control").begin_map();
  num("kp", c.kp).num("kd", c.kd).num("control_rate", c.control_rate).num("sensing_rate", c.sensing_rate);
  num("cond_threshold", c.cond_threshold).num("torque_limit", c.torque_limit).num("max_cond_b", c.max_cond_b);
  num("coulomb_smoothing", c.coulomb_smoothing);
  end_map();
  limits("limits", rb.limits);  // what the plan was checked against (README "Limits")
  end_map();
  return *this;
}

YamlOut& YamlOut::limits(const char* k, const Limits& lm) {
  if (!lm.any()) return *this;
  key(k).begin_map();
  auto both = [&](const char* name, const std::array<double, 2>& v) {
    if (std::isfinite(v[0]) || std::isfinite(v[1])) key(name).begin_seq(Style::flow).number(v[0]).number(v[1]).end_seq();
  };
  both("joint_velocity", lm.joint_velocity);
  both("joint_acceleration", lm.joint_acceleration);
  if (lm.has_range(0) || lm.has_range(1)) {
    key("joint_range").begin_seq(Style::flow);
    for (int j = 0; j < 2; ++j) {
      const bool r = lm.has_range(j);  // a joint without a range is written [-.inf, .inf]
      begin_seq(Style::flow).number(r ? lm.joint_min[j] : -Limits::kNone).number(r ? lm.joint_max[j] : Limits::kNone).end_seq();
    }
    end_seq();
  }
  if (std::isfinite(lm.task_speed)) num("task_speed", lm.task_speed);
  return end_map();
}

bool YamlOut::good() const { return e_->good(); }
std::string YamlOut::error() const { return e_->GetLastError(); }
std::string YamlOut::str() const { return e_->c_str(); }

YamlOut YamlOutAccess::wrap(YAML::Emitter& e) { return YamlOut(e); }

}  // namespace fivebar::io
