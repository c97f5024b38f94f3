// A YAML emitter for the documents the library writes (trajectory, simulation report, ...), so
// that layers above io write their blocks without depending on yaml-cpp: numbers are written with
// 17 significant digits (they round-trip bit-exactly) or as .nan / .inf / -.inf.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>

namespace YAML {
class Emitter;
}

namespace fivebar::io {

class YamlOut {
 public:
  enum class Style { block, flow };
  YamlOut();  // a document of its own; str() gives it
  ~YamlOut();
  YamlOut(const YamlOut&) = delete;
  YamlOut& operator=(const YamlOut&) = delete;

  YamlOut& begin_map(Style s = Style::block);
  YamlOut& end_map();
  YamlOut& begin_seq(Style s = Style::block);
  YamlOut& end_seq();
  YamlOut& key(const char* k);  // the next value is that key's
  YamlOut& key(const std::string& k);
  YamlOut& value(const std::string& s);  // quoted only where YAML needs it
  YamlOut& value(const char* s);
  YamlOut& quoted(const std::string& s);  // always double-quoted
  YamlOut& value(bool b);
  YamlOut& value(int i);
  YamlOut& value(long i);
  YamlOut& value(unsigned long i);
  YamlOut& value(unsigned long long i);
  YamlOut& number(double x);  // %.17g, or .nan, .inf, -.inf
  YamlOut& comment(const std::string& text);

  // key: number, key: [x, y] (flow), and the robot block of the trajectory and report files:
  // {file, name, geometry, working_mode, dynamics, control}.
  YamlOut& num(const char* k, double x) { return key(k).number(x); }
  YamlOut& vec(const char* k, const Vec2& v);
  YamlOut& robot(const char* k, const std::string& file, const Robot& robot, const std::string& sha256 = "");
  // `k: {joint_velocity: [..], ...}`, the finite limits only (README "Limits"); nothing when none.
  YamlOut& limits(const char* k, const Limits& limits);

  bool good() const;
  std::string error() const;  // the emitter's last error, when !good()
  std::string str() const;    // the document so far

 private:
  friend struct YamlOutAccess;  // io's writers wrap their own emitter
  explicit YamlOut(YAML::Emitter& e);
  std::unique_ptr<YAML::Emitter> own_;
  YAML::Emitter* e_;
};

}  // namespace fivebar::io
