#include <fivebar/io/robot_file.hpp>

#include "io/robot_node.hpp"
#include "io/yaml_read.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <vector>

namespace fivebar::io {
namespace {

namespace fs = std::filesystem;
using Keys = YamlReader::Keys;

const Keys kTopKeys = {"name", "geometry", "working_mode", "dynamics", "friction", "control", "limits"};
const Keys kLimitKeys = {"joint_velocity", "joint_acceleration", "joint_range", "task_speed"};
const Keys kFrictionKeys = {"fs_static1", "fs_static2", "stribeck_velocity"};
const Keys kLengthKeys = {"a", "l1", "l2", "l3", "l4"};
const Keys kDynamicKeys = {"m3", "zz1", "zz2", "fs1", "fs2", "fv1", "fv2"};
const Keys kControlKeys = {"kp",           "kd",         "control_rate",     "sensing_rate",
                           "cond_threshold", "torque_limit", "max_cond_b", "coulomb_smoothing",
                           "friction_compensation", "ki", "integral_limit"};

// Short human form of a computed number.
std::string num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

// Precision and uncertainty: >= 0 and, as the sampled plants draw N(value, σ) truncated at 3σ,
// small enough that every sample keeps the value's sign (README "Robot files").
constexpr Range kSpread{0.0, 1e300, false};

const Keys kEmbeddedTopKeys = {"file", "sha256", "name", "geometry", "working_mode", "dynamics", "control", "limits"};

// The robot file reader; with `embedded`, the robot a trajectory YAML records (YamlOut::robot):
// the same keys, ranges and checks, under `prefix`, with plain numbers for the entries (no
// precision or uncertainty) and the file it was loaded from.
class Loader : public YamlReader {
 public:
  explicit Loader(std::string path, std::string prefix = "", bool embedded = false)
      : YamlReader(std::move(path)), pre_(std::move(prefix)), embedded_(embedded) {}

  Robot load(const YAML::Node& root) {
    if (!embedded_) {
      if (!root.IsDefined() || root.IsNull()) fail_at(YAML::Mark::null_mark(), "", "file is empty");
      unique_keys(root);
    }
    check_map(root, pre_, embedded_ ? kEmbeddedTopKeys : kTopKeys);
    if (const YAML::Node f = root["file"]; embedded_ && f.IsDefined() && !f.IsScalar())  // may be "" (a robot built in code)
      fail(f, k("file"), "expected the path of the robot file, got " + describe(f));
    if (const YAML::Node h = root["sha256"]; embedded_ && h.IsDefined() &&
                                             !(h.IsScalar() && h.Scalar().size() == 64 &&
                                               h.Scalar().find_first_not_of("0123456789abcdef") == std::string::npos))
      fail(h, k("sha256"), "expected 64 lowercase hex digits (the robot file's SHA-256), got " + describe(h));
    Robot r;
    r.name = name(root);
    r.working_mode = working_mode(root);
    geometry(require(root, pre_, "geometry"), r);
    dynamics(require(root, pre_, "dynamics"), r);
    const YAML::Node fr = root["friction"];
    if (!embedded_ && fr.IsDefined() && !fr.IsNull()) friction(fr, r);
    const YAML::Node control = root["control"];
    if (control.IsDefined() && !control.IsNull()) read_control(control, r.control);
    const YAML::Node limits = root["limits"];
    if (limits.IsDefined() && !limits.IsNull()) read_limits(limits, r.limits);
    return r;
  }

 // read_limits at a node of another file (the CSV sidecar), keys named `key`.
  void read_limits_at(const YAML::Node& n, Limits& lm, const std::string& key) const { read_limits(n, lm, key.c_str()); }

 private:
  std::string k(const std::string& key) const { return dotted(pre_, key); }

  double bounded(const YAML::Node& n, const std::string& key, const Range& r) const {
    const double x = number(n, key);
    if (const std::string why = outside(r, x); !why.empty()) fail(n, key, why + ", got " + describe(n));
    return x;
  }

  std::string name(const YAML::Node& root) const {
    return string(require(root, pre_, "name"), k("name"));
  }

  WorkingMode working_mode(const YAML::Node& root) const {
    const YAML::Node n = require(root, pre_, "working_mode");
    const std::string s = string(n, k("working_mode"));
    const auto m = parse_working_mode(s);
    if (!m)
      fail(n, k("working_mode"),
           "unknown working mode '" + s + "' (accepted: elbows-out, elbows-in, +-, -+, ++, --)");
    return *m;
  }

  // An entry {value: v, <extra>: e}: value required in `r`, extra optional, >= 0 and at most a
  // third of the value (strictly, for a value that must stay positive).
  double entry(const YAML::Node& section, const std::string& prefix, const char* k,
               const char* extra, const Range& r, double& extra_out) const {
    const std::string key = dotted(prefix, k);
    const YAML::Node n = require(section, prefix, k);
    if (embedded_) {  // a plain number: the value alone
      extra_out = 0.0;
      return bounded(n, key, r);
    }
    check_map(n, key, {"value", extra});
    const double v = bounded(require(n, key, "value"), key + ".value", r);
    const YAML::Node e = n[extra];
    extra_out = e.IsDefined() ? bounded(e, key + "." + extra, kSpread) : 0.0;
    const bool positive = r.lo > 0 || r.lo_open;
    if (positive ? !(3 * extra_out < v) : !(3 * extra_out <= v))
      fail(e, key + "." + extra,
           num(extra_out) + " is more than a third of the value " + num(v) + ": a sampled plant (N(value, " + extra +
               ") truncated at 3 sigma) could have " + k + (positive ? " <= 0" : " < 0"));
    return v;
  }

  void geometry(const YAML::Node& s, Robot& r) const {
    const std::string sec = k("geometry");
    check_map(s, sec, kLengthKeys);
    Geometry& g = r.geometry;
    Geometry& p = r.precision;
    g.a = entry(s, sec, "a", "precision", ranges::length, p.a);
    g.l1 = entry(s, sec, "l1", "precision", ranges::length, p.l1);
    g.l2 = entry(s, sec, "l2", "precision", ranges::length, p.l2);
    g.l3 = entry(s, sec, "l3", "precision", ranges::length, p.l3);
    g.l4 = entry(s, sec, "l4", "precision", ranges::length, p.l4);

    // C must lie in both legs' reach annuli: around A radii [|l1-l2|, l1+l2], around E
    // [|l4-l3|, l4+l3], centres a apart. They meet iff neither is too far nor inside the other's hole.
    const double reach1 = g.l1 + g.l2, hole1 = std::abs(g.l1 - g.l2);
    const double reach2 = g.l4 + g.l3, hole2 = std::abs(g.l4 - g.l3);
    if (g.a > reach1 + reach2)
      fail(s, sec,
           "cannot close: a = " + num(g.a) + " exceeds (l1 + l2) + (l4 + l3) = " +
               num(reach1 + reach2) + " by " + num(g.a - reach1 - reach2) +
               " (no point C is reachable by both legs)");
    if (g.a + reach1 < hole2)
      fail(s, sec,
           "cannot close: a + l1 + l2 = " + num(g.a + reach1) + " is less than |l4 - l3| = " +
               num(hole2) + " by " + num(hole2 - g.a - reach1) +
               " (leg 1's reach lies inside the hole of leg 2's)");
    if (g.a + reach2 < hole1)
      fail(s, sec,
           "cannot close: a + l4 + l3 = " + num(g.a + reach2) + " is less than |l1 - l2| = " +
               num(hole1) + " by " + num(hole1 - g.a - reach2) +
               " (leg 2's reach lies inside the hole of leg 1's)");
  }

  void dynamics(const YAML::Node& s, Robot& r) const {
    const std::string sec = k("dynamics");
    check_map(s, sec, kDynamicKeys);
    DynamicParams& d = r.dynamics;
    DynamicParams& u = r.uncertainty;
    const char* x = "uncertainty";
    d.m3 = entry(s, sec, "m3", x, ranges::mass, u.m3);
    d.zz1 = entry(s, sec, "zz1", x, ranges::inertia, u.zz1);
    d.zz2 = entry(s, sec, "zz2", x, ranges::inertia, u.zz2);
    d.fs1 = entry(s, sec, "fs1", x, ranges::friction, u.fs1);
    d.fs2 = entry(s, sec, "fs2", x, ranges::friction, u.fs2);
    d.fv1 = entry(s, sec, "fv1", x, ranges::friction, u.fv1);
    d.fv2 = entry(s, sec, "fv2", x, ranges::friction, u.fv2);
  }

  // Optional section (README "Robot files"): breakaway torques >= fs, Stribeck velocity.
  void friction(const YAML::Node& s, Robot& r) const {
    const std::string sec = k("friction");
    check_map(s, sec, kFrictionKeys);
    FrictionParams& f = r.friction;
    FrictionParams& u = r.friction_uncertainty;
    const double fs[2] = {r.dynamics.fs1, r.dynamics.fs2};
    double* st[2] = {&f.fs_static1, &f.fs_static2};
    double* su[2] = {&u.fs_static1, &u.fs_static2};
    for (int i = 0; i < 2; ++i) {
      const char* key = i == 0 ? "fs_static1" : "fs_static2";
      if (!s[key].IsDefined()) continue;  // 0: breakaway = fs (of each sampled plant, too)
      *st[i] = entry(s, sec, key, "uncertainty", ranges::friction, *su[i]);
      if (*st[i] < fs[i])
        fail(s[key], dotted(sec, key),
             "breakaway torque " + num(*st[i]) + " N·m is below the Coulomb level dynamics.fs" + std::to_string(i + 1) +
                 " = " + num(fs[i]) + " N·m (static friction is at least the kinetic)");
    }
    if (s["stribeck_velocity"].IsDefined())
      f.stribeck_velocity = entry(s, sec, "stribeck_velocity", "uncertainty", ranges::stribeck_velocity, u.stribeck_velocity);
  }

  // Optional key: left at its default when absent.
  void optional(const YAML::Node& s, const char* key, const Range& r, double& out) const {
    const YAML::Node n = s[key];
    if (n.IsDefined()) out = bounded(n, dotted(k("control"), key), r);
  }

  void read_control(const YAML::Node& s, ControlParams& c) const {
    check_map(s, k("control"), kControlKeys);
    optional(s, "kp", ranges::kp, c.kp);
    optional(s, "kd", ranges::kd, c.kd);
    optional(s, "control_rate", ranges::control_rate, c.control_rate);
    optional(s, "sensing_rate", ranges::sensing_rate, c.sensing_rate);
    optional(s, "cond_threshold", ranges::cond_threshold, c.cond_threshold);
    optional(s, "torque_limit", ranges::torque_limit, c.torque_limit);
    optional(s, "max_cond_b", ranges::max_cond_b, c.max_cond_b);
    optional(s, "coulomb_smoothing", ranges::coulomb_smoothing, c.coulomb_smoothing);
    optional(s, "ki", ranges::ki, c.ki);
    optional(s, "integral_limit", ranges::integral_limit, c.integral_limit);
    if (const YAML::Node n = s["friction_compensation"]; n.IsDefined()) {
      const std::string v = string(n, dotted(k("control"), "friction_compensation"));
      const std::optional<FrictionCompensation> f = parse_friction_compensation(v);
      if (!f)
        fail(n, dotted(k("control"), "friction_compensation"),
             "unknown compensation '" + v + "' (accepted: measured, desired, desired+error, none)");
      c.friction_compensation = *f;
    }

    const double ratio = c.sensing_rate / c.control_rate;
    if (!rates_compatible(c.sensing_rate, c.control_rate)) {
      // Blame sensing_rate if given, else control_rate (one of them is, defaults are consistent).
      const bool has_sensing = s["sensing_rate"].IsDefined();
      const YAML::Node at = has_sensing ? s["sensing_rate"] : s["control_rate"];
      fail(at, k(has_sensing ? "control.sensing_rate" : "control.control_rate"),
           "sensing_rate = " + num(c.sensing_rate) + " must be an integer multiple, 1 to " +
               std::to_string(kMaxSensingPerControl) + " times, of control_rate = " + num(c.control_rate) +
               " (ratio " + num(ratio) + ")");
    }
  }

  // [x1, x2], each in `r`; with `none`, `none` itself (.inf, or -.inf for a range's min) is
  // accepted too: no limit for that joint.
  void pair(const YAML::Node& n, const std::string& key, const Range& r, double out[2], const double* none = nullptr) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected a list of two numbers [joint 1, joint 2], got " + describe(n));
    for (size_t j = 0; j < 2; ++j) {
      const YAML::Node e = n[j];
      const double nj = none != nullptr ? none[j] : 0.0;
      const bool infinite = numeric_scalar(e) && is_yaml_special(e.Scalar()) &&  // unquoted .inf, not .nan
                            e.Scalar().find_first_of("aA") == std::string::npos;
      if (none != nullptr && infinite && (e.Scalar()[0] == '-') == (nj < 0)) {  // .inf, not .nan
        out[j] = nj;
        continue;
      }
      out[j] = bounded(e, key + "[" + std::to_string(j) + "]", r);
    }
  }

  static constexpr double kNoLimit[2] = {Limits::kNone, Limits::kNone}, kNoRange[2] = {-Limits::kNone, Limits::kNone};
  // README "Limits": optional motion limits, every entry optional.
  void read_limits(const YAML::Node& s, Limits& lm, const char* key = "limits") const {
    const std::string sec = k(key);
    check_map(s, sec, kLimitKeys);
    double two[2];
    if (const YAML::Node n = s["joint_velocity"]; n.IsDefined()) {
      pair(n, dotted(sec, "joint_velocity"), ranges::joint_velocity, two, kNoLimit);
      lm.joint_velocity = {two[0], two[1]};
    }
    if (const YAML::Node n = s["joint_acceleration"]; n.IsDefined()) {
      pair(n, dotted(sec, "joint_acceleration"), ranges::joint_acceleration, two, kNoLimit);
      lm.joint_acceleration = {two[0], two[1]};
    }
    if (const YAML::Node n = s["joint_range"]; n.IsDefined()) {
      const std::string key = dotted(sec, "joint_range");
      if (!n.IsSequence() || n.size() != 2)
        fail(n, key, "expected [[min1, max1], [min2, max2]] (rad), got " + describe(n));
      for (size_t j = 0; j < 2; ++j) {
        const std::string kj = key + "[" + std::to_string(j) + "]";
        if (!n[j].IsSequence() || n[j].size() != 2) fail(n[j], kj, "expected [min, max] (rad), got " + describe(n[j]));
        pair(n[j], kj, ranges::joint_angle, two, kNoRange);
        if (std::isfinite(two[0]) != std::isfinite(two[1]))
          fail(n[j], kj, "give both ends (a range) or [-.inf, .inf] (no range for this joint)");
        if (!(two[0] < two[1]))
          fail(n[j], kj, "min " + num(two[0]) + " rad must be below max " + num(two[1]) + " rad");
        if (std::isfinite(two[0]) && two[1] - two[0] >= Limits::kTwoPi)
          fail(n[j], kj, "[" + num(two[0]) + ", " + num(two[1]) + "] rad is 2π or wider, which limits nothing (the angle is "
                         "taken modulo 2π); write [-.inf, .inf] for no range");
        lm.joint_min[j] = two[0];
        lm.joint_max[j] = two[1];
      }
    }
    if (const YAML::Node n = s["task_speed"]; n.IsDefined())
      lm.task_speed = bounded(n, dotted(sec, "task_speed"), ranges::task_speed);
  }

  std::string pre_;
  bool embedded_;
};

}  // namespace

Robot read_embedded_robot(const std::string& path, const YAML::Node& n, const std::string& prefix) {
  return Loader(path, prefix, true).load(n);
}

Limits read_limits(const std::string& path, const YAML::Node& n, const std::string& prefix) {
  Limits lm;
  Loader(path, "", true).read_limits_at(n, lm, prefix);
  return lm;
}

Result<Robot, IoFailure> load_robot(const std::string& path) {
  return catching<Robot>([&] {
    Loader loader(path);
    const YAML::Node doc = loader.load_single_document("a robot file", kMaxRobotFileBytes);
    try {
      return loader.load(doc);
    } catch (const YAML::Exception& e) {  // not expected; keep the path in the message anyway
      loader.fail_at(e.mark, "", e.msg);
    }
  });
}

Result<Robot, IoFailure> parse_robot(const std::string& text, const std::string& name) {
  return catching<Robot>([&] {
    Loader loader(name);
    if (text.size() > kMaxRobotFileBytes)
      loader.fail_at(YAML::Mark::null_mark(), "",
                     "is " + size_text(static_cast<double>(text.size())) + ", more than the " +
                         size_text(kMaxRobotFileBytes) + " a robot file may be");
    check_text(name, text);
    const YAML::Node doc = load_one_document(name, text);
    try {
      return loader.load(doc);
    } catch (const YAML::Exception& e) {
      loader.fail_at(e.mark, "", e.msg);
    }
  });
}

Result<std::string, IoFailure> find_data_file(const std::string& name) {
  using R = Result<std::string, IoFailure>;
  if (name.empty()) return R::failure(IoFailure::cannot_open, "", "find_data_file: empty file name");
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("FIVEBAR_DATA_DIR"); env != nullptr && *env != '\0')
    dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path() / ".." / "share" / "fivebar-plan");
  // The source tree only for a program of the build tree: an installed library never looks there.
  const std::string build_dir = std::string(FIVEBAR_BUILD_DIR) + "/";
  if (!ec && exe.lexically_normal().string().compare(0, build_dir.size(), build_dir) == 0)
    dirs.emplace_back(FIVEBAR_SOURCE_DATA_DIR);
  dirs.emplace_back(FIVEBAR_DATA_INSTALL_DIR);
  if (std::string(FIVEBAR_DATA_PACKAGE_DIR) != FIVEBAR_DATA_INSTALL_DIR) dirs.emplace_back(FIVEBAR_DATA_PACKAGE_DIR);

  std::string tried;
  for (const fs::path& d : dirs) {
    const fs::path p = (d / name).lexically_normal();
    // The first that exists, even if it is not a regular file: its reader then says what is wrong
    // (a directory or /dev/zero in FIVEBAR_DATA_DIR was skipped silently for the bundled robot).
    if (fs::exists(p, ec)) return R::success(p.string());
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  return R::failure(IoFailure::cannot_open, "",
                    "cannot find data file '" + name + "'; looked for " + (tried.empty() ? std::string("nothing") : tried) +
                        " (set FIVEBAR_DATA_DIR to the directory holding it)");
}

Result<std::string, IoFailure> default_robot_path() { return find_data_file("fivebar_ifma.yaml"); }

}  // namespace fivebar::io
