// Robot file loading and validation (io/robot_file.hpp), and data-file lookup.
#include <fivebar/io/robot_file.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <tuple>

#include "fifo_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using fivebar::ControlParams;
using fivebar::Robot;
using fivebar::WorkingMode;
using fivebar::io::IoFailure;

std::string test_file(const std::string& name) { return std::string(FIVEBAR_TEST_DATA_DIR) + "/" + name; }
std::string bundled_file(const std::string& name) {
  return std::string(FIVEBAR_BUNDLED_DATA_DIR) + "/" + name;
}

// The message of the refusal to load `path` ("" and a failure if it loads).
std::string load_error(const std::string& path) {
  const fivebar::Result<Robot, IoFailure> r = fivebar::io::load_robot(path);
  if (r.ok()) {
    ADD_FAILURE() << path << " loaded without error";
    return "";
  }
  EXPECT_NE(r.error.kind, IoFailure::ok);
  return r.error.message;
}
Robot load(const std::string& path) {
  const fivebar::Result<Robot, IoFailure> r = fivebar::io::load_robot(path);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.value;
}

// Sets (or, with nullopt, unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value->c_str(), 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

void expect_default_control(const ControlParams& c) {
  const ControlParams d;
  EXPECT_EQ(c.kp, d.kp);
  EXPECT_EQ(c.kd, d.kd);
  EXPECT_EQ(c.control_rate, d.control_rate);
  EXPECT_EQ(c.sensing_rate, d.sensing_rate);
  EXPECT_EQ(c.cond_threshold, d.cond_threshold);
  EXPECT_EQ(c.torque_limit, d.torque_limit);
  EXPECT_EQ(c.max_cond_b, d.max_cond_b);
  EXPECT_EQ(c.coulomb_smoothing, d.coulomb_smoothing);
}

// ---------------------------------------------------------------- valid files

TEST(RobotFile, LoadsBundledIfmaRobot) {
  const Robot r = load(bundled_file("fivebar_ifma.yaml"));
  EXPECT_EQ(r.name, "IFMA five-bar");
  EXPECT_DOUBLE_EQ(r.geometry.a, 0.2822);
  EXPECT_DOUBLE_EQ(r.geometry.l1, 0.2130);
  EXPECT_DOUBLE_EQ(r.geometry.l2, 0.1888);
  EXPECT_DOUBLE_EQ(r.geometry.l3, 0.1878);
  EXPECT_DOUBLE_EQ(r.geometry.l4, 0.2130);
  EXPECT_DOUBLE_EQ(r.precision.a, 1.0e-5);
  EXPECT_DOUBLE_EQ(r.precision.l1, 1.0e-5);
  EXPECT_DOUBLE_EQ(r.precision.l2, 1.0e-5);
  EXPECT_DOUBLE_EQ(r.precision.l3, 1.0e-5);
  EXPECT_DOUBLE_EQ(r.precision.l4, 1.0e-5);
  EXPECT_EQ(r.working_mode, (WorkingMode{+1, -1}));
  EXPECT_DOUBLE_EQ(r.dynamics.m3, 0.40);
  EXPECT_DOUBLE_EQ(r.dynamics.zz1, 1.83e-2);
  EXPECT_DOUBLE_EQ(r.dynamics.zz2, 1.96e-2);
  EXPECT_DOUBLE_EQ(r.dynamics.fs1, 2.94);
  EXPECT_DOUBLE_EQ(r.dynamics.fs2, 2.95);
  EXPECT_DOUBLE_EQ(r.dynamics.fv1, 6.76);
  EXPECT_DOUBLE_EQ(r.dynamics.fv2, 6.75);
  EXPECT_DOUBLE_EQ(r.uncertainty.m3, 0.02);
  EXPECT_DOUBLE_EQ(r.uncertainty.zz1, 6.97e-4);
  EXPECT_DOUBLE_EQ(r.uncertainty.zz2, 6.60e-4);
  EXPECT_DOUBLE_EQ(r.uncertainty.fs1, 0.10);
  EXPECT_DOUBLE_EQ(r.uncertainty.fs2, 0.09);
  EXPECT_DOUBLE_EQ(r.uncertainty.fv1, 0.018);
  EXPECT_DOUBLE_EQ(r.uncertainty.fv2, 0.17);
  EXPECT_DOUBLE_EQ(r.control.kp, 1150.0);
  EXPECT_DOUBLE_EQ(r.control.kd, 70.0);
  EXPECT_DOUBLE_EQ(r.control.control_rate, 250.0);
  EXPECT_DOUBLE_EQ(r.control.sensing_rate, 1000.0);
  EXPECT_DOUBLE_EQ(r.control.cond_threshold, 30.0);
  EXPECT_DOUBLE_EQ(r.control.torque_limit, 20.0);
  EXPECT_DOUBLE_EQ(r.control.max_cond_b, 10.0);
  EXPECT_DOUBLE_EQ(r.control.coulomb_smoothing, 0.05);
}

TEST(RobotFile, LoadsBundledSmallRobot) {
  const Robot r = load(bundled_file("fivebar_small.yaml"));
  EXPECT_EQ(r.name, "small five-bar (hypothetical)");
  EXPECT_DOUBLE_EQ(r.geometry.a, 0.10);
  EXPECT_DOUBLE_EQ(r.geometry.l1, 0.12);
  EXPECT_DOUBLE_EQ(r.geometry.l2, 0.15);
  EXPECT_DOUBLE_EQ(r.geometry.l3, 0.14);
  EXPECT_DOUBLE_EQ(r.geometry.l4, 0.12);
  EXPECT_DOUBLE_EQ(r.precision.l3, 2.0e-5);
  EXPECT_EQ(r.working_mode, (WorkingMode{+1, -1}));
  EXPECT_DOUBLE_EQ(r.dynamics.m3, 0.15);
  EXPECT_DOUBLE_EQ(r.dynamics.zz2, 4.7e-3);
  EXPECT_DOUBLE_EQ(r.dynamics.fv2, 1.85);
  EXPECT_DOUBLE_EQ(r.uncertainty.fs1, 0.04);
  EXPECT_DOUBLE_EQ(r.control.kp, 1600.0);
  EXPECT_DOUBLE_EQ(r.control.control_rate, 500.0);
  EXPECT_DOUBLE_EQ(r.control.sensing_rate, 2000.0);
  EXPECT_DOUBLE_EQ(r.control.torque_limit, 6.0);
  EXPECT_DOUBLE_EQ(r.control.max_cond_b, ControlParams{}.max_cond_b);  // not given: default
}

TEST(RobotFile, OptionalKeysTakeDefaults) {
  const Robot r = load(test_file("minimal.yaml"));
  EXPECT_EQ(r.name, "minimal five-bar");
  EXPECT_EQ(r.working_mode, (WorkingMode{-1, -1}));  // "--"
  EXPECT_DOUBLE_EQ(r.geometry.a, 0.25);
  EXPECT_EQ(r.precision.a, 0.0);
  EXPECT_EQ(r.precision.l4, 0.0);
  EXPECT_EQ(r.dynamics.fs1, 0.0);  // friction may be zero
  EXPECT_EQ(r.uncertainty.m3, 0.0);
  EXPECT_EQ(r.uncertainty.fv2, 0.0);
  expect_default_control(r.control);
}

TEST(RobotFile, PartialControlSectionKeepsOtherDefaults) {
  const Robot r = load(test_file("partial_control.yaml"));
  EXPECT_EQ(r.working_mode, (WorkingMode{-1, +1}));  // "-+"
  EXPECT_DOUBLE_EQ(r.dynamics.fv2, 6.75);           // written "+6.75"
  EXPECT_DOUBLE_EQ(r.uncertainty.m3, 0.02);
  EXPECT_EQ(r.uncertainty.zz1, 0.0);
  EXPECT_DOUBLE_EQ(r.control.kp, 900.0);
  EXPECT_DOUBLE_EQ(r.control.control_rate, 500.0);
  EXPECT_DOUBLE_EQ(r.control.sensing_rate, 500.0);
  const ControlParams d;
  EXPECT_EQ(r.control.kd, d.kd);
  EXPECT_EQ(r.control.cond_threshold, d.cond_threshold);
  EXPECT_EQ(r.control.torque_limit, d.torque_limit);
  EXPECT_EQ(r.control.max_cond_b, d.max_cond_b);
  EXPECT_EQ(r.control.coulomb_smoothing, d.coulomb_smoothing);
}

// ---------------------------------------------------------------- invalid files

struct ErrorCase {
  const char* file;    // in tests/data
  int line;            // 1-based; 0: the message has no line
  const char* key;     // dotted key; "" for file-level errors
  const char* reason;  // substring of the reason, with the offending value
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.file; }

class RobotFileErrors : public testing::TestWithParam<ErrorCase> {};

// The message is "<path>:<line>: <key>: <reason>".
TEST_P(RobotFileErrors, NamesFileLineKeyAndReason) {
  const ErrorCase& c = GetParam();
  const std::string path = test_file(c.file);
  const std::string msg = load_error(path);
  std::string prefix = path;
  if (c.line > 0) prefix += ":" + std::to_string(c.line);
  prefix += ": ";
  if (*c.key != '\0') prefix += std::string(c.key) + ": ";
  EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message: " << msg << "\nexpected prefix: " << prefix;
  EXPECT_NE(msg.find(c.reason), std::string::npos) << "message: " << msg << "\nexpected: " << c.reason;
  EXPECT_EQ(fivebar::io::load_robot(path).error.field, c.key);  // the field names the key alone
}

const ErrorCase kErrorCases[] = {
    // Missing required keys: reported at the enclosing map.
    {"missing_name.yaml", 3, "name", "missing required key 'name'"},
    {"missing_length.yaml", 4, "geometry.l3", "missing required key 'l3'"},
    {"missing_value.yaml", 17, "dynamics.fv2.value", "missing required key 'value'"},
    {"missing_working_mode.yaml", 2, "working_mode", "missing required key 'working_mode'"},
    {"missing_dynamics.yaml", 2, "dynamics", "missing required key 'dynamics'"},
    // Wrong types.
    {"string_value.yaml", 6, "geometry.l2.value", "expected a number, got 'abc'"},
    {"sequence_value.yaml", 11, "dynamics.m3.value", "expected a number, got a sequence '[0.40, 0.41]'"},
    {"map_value.yaml", 19, "control.kp", "expected a number, got a map '{value: 1150}'"},
    {"quoted_number.yaml", 5, "geometry.l1.value", "expected a number, got a quoted string '0.2130'"},
    {"null_value.yaml", 7, "geometry.l3.value", "expected a number, got null"},
    {"scalar_entry.yaml", 4, "geometry.a", "expected a map with keys value, precision, got '0.2822'"},
    {"section_not_map.yaml", 3, "geometry", "expected a map with keys a, l1, l2, l3, l4, got a sequence"},
    {"name_sequence.yaml", 2, "name", "expected a string, got a sequence '[test, five-bar]'"},
    {"empty_name.yaml", 2, "name", "must not be empty"},
    {"working_mode_map.yaml", 9, "working_mode", "expected a string, got a map"},
    {"not_a_map.yaml", 2, "", "expected a map with keys name, geometry, working_mode, dynamics, friction, control, limits, got 'just a string'"},
    // Non-finite numbers.
    {"nan_value.yaml", 12, "dynamics.zz1.value", "must be finite, got '.nan'"},
    {"inf_control.yaml", 24, "control.torque_limit", "must be finite, got '.inf'"},
    {"nan_precision.yaml", 4, "geometry.a.precision", "must be finite, got '.NaN'"},
    {"huge_value.yaml", 14, "dynamics.fs1.value", "out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got '1e999'"},
    // Ranges.
    {"zero_length.yaml", 8, "geometry.l4.value", "must be > 0, got '0'"},
    {"negative_length.yaml", 5, "geometry.l1.value", "must be > 0, got '-0.2130'"},
    {"zero_mass.yaml", 11, "dynamics.m3.value", "must be >= 1e-04, got '0.0'"},
    {"negative_inertia.yaml", 13, "dynamics.zz2.value", "must be >= 1e-07, got '-1.96e-2'"},
    {"negative_coulomb.yaml", 14, "dynamics.fs1.value", "must be >= 0, got '-0.1'"},
    {"negative_viscous.yaml", 17, "dynamics.fv2.value", "must be >= 0, got '-6.75'"},
    {"negative_precision.yaml", 6, "geometry.l2.precision", "must be >= 0, got '-1.0e-5'"},
    {"negative_uncertainty.yaml", 16, "dynamics.fv1.uncertainty", "must be >= 0, got '-0.018'"},
    {"zero_gain.yaml", 20, "control.kd", "must be > 0, got '0'"},
    {"negative_rate.yaml", 21, "control.control_rate", "must be >= 1, got '-250'"},
    {"zero_cond_threshold.yaml", 23, "control.cond_threshold", "must be > 1, got '0'"},
    {"zero_smoothing.yaml", 26, "control.coulomb_smoothing", "must be > 0, got '0'"},
    {"max_cond_b_one.yaml", 25, "control.max_cond_b", "must be > 1, got '1'"},
    {"sensing_not_multiple.yaml", 22, "control.sensing_rate",
     "sensing_rate = 1100 must be an integer multiple, 1 to 64 times, of control_rate = 250"},
    {"sensing_below_control.yaml", 22, "control.sensing_rate",
     "sensing_rate = 100 must be an integer multiple, 1 to 64 times, of control_rate = 250"},
    {"control_rate_not_divisor.yaml", 21, "control.control_rate",
     "sensing_rate = 1000 must be an integer multiple, 1 to 64 times, of control_rate = 300"},
    // Unknown and duplicate keys: reported at the key.
    {"unknown_key.yaml", 18, "dynamics.fv3",
     "unknown key 'fv3' (allowed: m3, zz1, zz2, fs1, fs2, fv1, fv2)"},
    {"unknown_top_key.yaml", 10, "mass",
     "unknown key 'mass' (allowed: name, geometry, working_mode, dynamics, friction, control, limits)"},
    {"unknown_entry_key.yaml", 4, "geometry.a.tolerance", "unknown key 'tolerance' (allowed: value, precision)"},
    {"unknown_control_key.yaml", 21, "control.kq", "unknown key 'kq' (allowed: kp, kd, control_rate,"},
    {"duplicate_key.yaml", 6, "geometry.l1", "duplicate key 'l1'"},
    // Working mode.
    {"bad_working_mode.yaml", 9, "working_mode",
     "unknown working mode 'elbow-out' (accepted: elbows-out, elbows-in, +-, -+, ++, --)"},
    // Geometries that cannot close.
    {"base_too_long.yaml", 4, "geometry",
     "cannot close: a = 1 exceeds (l1 + l2) + (l4 + l3) = 0.8026 by 0.1974"},
    {"leg1_in_hole.yaml", 4, "geometry", "cannot close: a + l1 + l2 = 0.11 is less than |l4 - l3| = 0.4 by 0.29"},
    {"leg2_in_hole.yaml", 4, "geometry", "cannot close: a + l4 + l3 = 0.11 is less than |l1 - l2| = 0.4 by 0.29"},
    // File-level problems (line as yaml-cpp reports it).
    {"syntax_error.yaml", 6, "", "YAML syntax error: end of map flow not found"},
    {"two_documents.yaml", 28, "", "expected one YAML document, found 2"},
    {"empty.yaml", 0, "", "file is empty"},
    {"no_such_file.yaml", 0, "", "cannot open file: No such file or directory"},
};

INSTANTIATE_TEST_SUITE_P(Cases, RobotFileErrors, testing::ValuesIn(kErrorCases),
                         [](const testing::TestParamInfo<ErrorCase>& info) {
                           std::string n = info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(RobotFile, MalformedAndOversizedFilesAreAnsweredAtOnce) {
  // A lone ',' sends yaml-cpp's LoadAll into a loop that grows memory; the reader answers.
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/comma.yaml") << ",";
  EXPECT_NE(load_error(dir + "/comma.yaml").find("comma.yaml:1: YAML syntax error: no YAML document can start with ','"),
            std::string::npos);
  EXPECT_EQ(fivebar::io::load_robot(dir + "/comma.yaml").error.kind, IoFailure::syntax_error);
  // A robot file is a few kB: 2 MB of it is refused before parsing.
  {
    std::ofstream big(dir + "/big.yaml");
    for (int i = 0; i < 80000; ++i) big << "# padding padding padding\n";
  }
  EXPECT_NE(load_error(dir + "/big.yaml").find("more than the 1.0 MiB a robot file may be"), std::string::npos)
      << load_error(dir + "/big.yaml");
}

// Values a five-bar cannot have (a unit or typing error) are refused with the range; so are
// uncertainties that would let a sampled plant (N(value, σ) truncated at 3σ) change sign.
TEST(RobotFile, ImplausibleValuesAreRefusedWithTheirRange) {
  std::ifstream in(bundled_file("fivebar_ifma.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  struct Case {
    const char* from;
    const char* to;
    const char* want;
  } cases[] = {
      {"m3:  {value: 0.40, ", "m3:  {value: 4000, ", "dynamics.m3.value: must be at most 1000, got '4000'"},
      {"uncertainty: 0.02}      # kg", "uncertainty: 0.2}      # kg",
       "dynamics.m3.uncertainty: 0.2 is more than a third of the value 0.4"},
      {"l1: {value: 0.2130, precision: 1.0e-5}", "l1: {value: 21.30, precision: 1.0e-5}",
       "geometry.l1.value: must be at most 10, got '21.30'"},
  };
  for (const Case& c : cases) {
    std::string t = text;
    const size_t at = t.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    t.replace(at, std::strlen(c.from), c.to);
    const std::string path = ::testing::TempDir() + "/implausible.yaml";
    std::ofstream(path) << t;
    const std::string msg = load_error(path);
    EXPECT_NE(msg.find(c.want), std::string::npos) << msg;
  }
  const std::string path = ::testing::TempDir() + "/rate.yaml";
  std::ofstream(path) << text.substr(0, text.find("control:")) << "control:\n  control_rate: 1e9\n";
  EXPECT_NE(load_error(path).find("control.control_rate: must be at most 20000"), std::string::npos) << load_error(path);
}

// README "Limits": the optional section, partial limits (.inf for one joint) and its refusals.
TEST(RobotFile, LimitsSectionAndItsRefusals) {
  std::ifstream in(bundled_file("fivebar_ifma.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = ss.str();
  EXPECT_FALSE(load(bundled_file("fivebar_ifma.yaml")).limits.any());  // the paper gives none
  const std::string path = ::testing::TempDir() + "/limits.yaml";
  std::ofstream(path) << base << "limits:\n  joint_velocity: [3, .inf]\n  joint_acceleration: [50, 60]\n"
                      << "  joint_range: [[-0.5, 3.5], [-.inf, .inf]]\n  task_speed: 1.5\n";
  const Robot r = load(path);
  EXPECT_EQ(r.limits.joint_velocity[0], 3.0);
  EXPECT_EQ(r.limits.joint_velocity[1], INFINITY);
  EXPECT_EQ(r.limits.joint_acceleration[1], 60.0);
  EXPECT_TRUE(r.limits.has_range(0));
  EXPECT_FALSE(r.limits.has_range(1));
  EXPECT_EQ(r.limits.joint_min[0], -0.5);
  EXPECT_EQ(r.limits.task_speed, 1.5);
  EXPECT_TRUE(r.limits.any());
  const struct {
    const char* section;
    const char* want;
  } cases[] = {
      {"  joint_velocity: [0, 3]\n", "limits.joint_velocity[0]: must be > 0, got '0'"},
      {"  joint_velocity: [-1, 3]\n", "limits.joint_velocity[0]: must be > 0, got '-1'"},
      {"  joint_velocity: [.nan, 3]\n", "limits.joint_velocity[0]: must be finite, got '.nan'"},
      {"  joint_velocity: [3, -.inf]\n", "limits.joint_velocity[1]: must be finite, got '-.inf'"},
      {"  joint_velocity: 3\n", "limits.joint_velocity: expected a list of two numbers [joint 1, joint 2], got '3'"},
      {"  joint_acceleration: [1e9, 3]\n", "limits.joint_acceleration[0]: must be at most 1e+07"},
      {"  joint_range: [[1, 0.5], [0, 1]]\n", "limits.joint_range[0]: min 1 rad must be below max 0.5 rad"},
      {"  joint_range: [[0, .inf], [0, 1]]\n", "limits.joint_range[0]: give both ends (a range) or [-.inf, .inf]"},
      {"  joint_range: [[0, 1]]\n", "limits.joint_range: expected [[min1, max1], [min2, max2]] (rad)"},
      {"  joint_range: [[0, 1], [0, 9]]\n", "limits.joint_range[1][1]: must be at most 7, got '9'"},
      {"  task_speed: 0\n", "limits.task_speed: must be > 0, got '0'"},
      {"  joint_range: [[-3.5, 3.5], [0, 1]]\n", "limits.joint_range[0]: [-3.5, 3.5] rad is 2π or wider, which limits nothing"},
      {"  joint_speed: [1, 1]\n", "joint_speed"},
  };
  for (const auto& c : cases) {
    std::ofstream(path) << base << "limits:\n" << c.section;
    const std::string msg = load_error(path);
    EXPECT_NE(msg.find(c.want), std::string::npos) << c.section << " -> " << msg;
  }
}

TEST(RobotFile, DirectoryIsNotARobotFile) {
  const std::string msg = load_error(FIVEBAR_TEST_DATA_DIR);
  EXPECT_EQ(msg, std::string(FIVEBAR_TEST_DATA_DIR) + ": is a directory, not a robot file");
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A pipe (`--robot <(cat r.yaml)`) is read; one that holds more than the cap is refused after
// cap + 1 bytes, as a regular file is before it is read (README "Bad input").
TEST(RobotFile, PipesAreReadUpToTheCap) {
  const std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  const std::string fifo = ::testing::TempDir() + "/robot_fifo";
  const auto ok = fivebar::test::through_fifo(fifo, text, [&] { return fivebar::io::load_robot(fifo); });
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.value.name, load(bundled_file("fivebar_ifma.yaml")).name);

  std::string big = text;
  while (big.size() <= fivebar::io::kMaxRobotFileBytes) big += "# padding padding padding padding\n";
  const auto r = fivebar::test::through_fifo(fifo, big, [&] { return fivebar::io::load_robot(fifo); });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, IoFailure::invalid);
  EXPECT_EQ(r.error.message,
            fifo + ": holds more than the 1.0 MiB a robot file may be (not a regular file: read up to the limit)");
}

// ---------------------------------------------------------------- data-file lookup

class FindDataFile : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fivebar_io_" + std::to_string(getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.lexically_normal().string();
  }
  fs::path dir_;
};

TEST_F(FindDataFile, LooksInEnvironmentDirFirst) {
  const std::string probe = write("probe.yaml", "x: 1\n");
  const std::string copy = write("fivebar_ifma.yaml", "name: shadow\n");
  ScopedEnv env("FIVEBAR_DATA_DIR", dir_.string());
  EXPECT_EQ(fivebar::io::find_data_file("probe.yaml").value, probe);
  EXPECT_EQ(fivebar::io::find_data_file("fivebar_ifma.yaml").value, copy);  // shadows the bundled one
  EXPECT_EQ(fivebar::io::default_robot_path().value, copy);
}

TEST_F(FindDataFile, FallsBackToBundledData) {
  ScopedEnv env("FIVEBAR_DATA_DIR", dir_.string());  // exists, but holds no robot file
  const std::string path = fivebar::io::default_robot_path().value;
  EXPECT_TRUE(fs::is_regular_file(path)) << path;
  EXPECT_EQ(load(path).name, "IFMA five-bar");
}

TEST_F(FindDataFile, WorksWithoutEnvironment) {
  ScopedEnv env("FIVEBAR_DATA_DIR", std::nullopt);
  const std::string path = fivebar::io::find_data_file("fivebar_small.yaml").value;
  EXPECT_EQ(load(path).name, "small five-bar (hypothetical)");
}

TEST_F(FindDataFile, MissingFileListsWhereItLooked) {
  ScopedEnv env("FIVEBAR_DATA_DIR", dir_.string());
  const fivebar::Result<std::string, IoFailure> found = fivebar::io::find_data_file("no_such_data_file.yaml");
  ASSERT_FALSE(found.ok()) << "no error";
  EXPECT_EQ(found.error.kind, IoFailure::cannot_open);
  {
    const std::string msg = found.error.message;
    EXPECT_NE(msg.find("cannot find data file 'no_such_data_file.yaml'"), std::string::npos) << msg;
    EXPECT_NE(msg.find((dir_ / "no_such_data_file.yaml").lexically_normal().string()), std::string::npos)
        << msg;
    EXPECT_NE(msg.find(FIVEBAR_BUNDLED_DATA_DIR), std::string::npos) << msg;
    EXPECT_NE(msg.find("FIVEBAR_DATA_DIR"), std::string::npos) << msg;
  }
}

}  // namespace

namespace {
// NUL bytes and control characters (other than tab, CR, LF) are not text: refused with the line and
// the column, and a device is refused at its first bytes (README "Bad input").
TEST(RobotFile, BytesThatAreNotTextAreRefused) {
  const std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  const size_t line3 = text.find('\n', text.find('\n') + 1) + 1;
  std::string nul = text;
  nul[line3 + 4] = '\0';
  const std::string p = ::testing::TempDir() + "/nul.yaml";
  std::ofstream(p, std::ios::binary) << nul;
  EXPECT_EQ(load_error(p), p + ":3: NUL byte (column 5); not a text file");
  EXPECT_EQ(fivebar::io::load_robot(p).error.kind, IoFailure::syntax_error);
  std::string esc = text;
  esc.insert(line3, "\x1b[2J");
  EXPECT_EQ(fivebar::io::parse_robot(esc, "esc.yaml").error.message,
            "esc.yaml:3: control character \\x1b (column 1); not a text file");
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero:1: NUL byte (column 1); not a text file");
  const std::string u = load_error("/dev/urandom");
  EXPECT_EQ(u.rfind("/dev/urandom:", 0), 0u) << u;
  EXPECT_NE(u.find("; not a text file"), std::string::npos) << u;
  // Tabs and CRLF line ends are text.
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_TRUE(fivebar::io::parse_robot(crlf, "crlf.yaml").ok()) << fivebar::io::parse_robot(crlf, "crlf.yaml").error.message;
}
}  // namespace

namespace {
// Values shown in messages have their control characters escaped (a YAML "\x1b" is one): the
// message stays one printable line.
TEST(RobotFile, MessagesAreOnePrintableLine) {
  std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  const std::string from = "working_mode: elbows-out";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "working_mode: \"out\\x1b[2J\\n\\tx\"");
  const std::string m = fivebar::io::parse_robot(text, "r.yaml").error.message;
  EXPECT_NE(m.find(": working_mode: unknown working mode 'out\\x1b[2J\\n\\tx' (accepted:"), std::string::npos) << m;
  EXPECT_EQ(m.find_first_of("\x1b\n\t"), std::string::npos) << m;
  text = read_all(bundled_file("fivebar_ifma.yaml")) + "\"k\\ey\": 1\n";
  const auto k = fivebar::io::parse_robot(text, "k.yaml");
  EXPECT_NE(k.error.message.find(": k\\x1by: unknown key 'k\\x1by' (allowed:"), std::string::npos) << k.error.message;
  EXPECT_EQ(k.error.field, "k\\x1by");
}
}  // namespace

namespace {
// yaml-cpp keeps one of two equal keys silently: every map is checked, at every level, and the
// refusal names the second key and the line of the first.
TEST(RobotFile, DuplicateKeysAreRefusedAtEveryLevel) {
  const std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  auto line_of = [&](const std::string& t, const std::string& what) {
    return std::to_string(1 + std::count(t.begin(), t.begin() + static_cast<long>(t.find(what)), '\n'));
  };
  const std::string top = text + "name: again\n";
  const std::string top_line = line_of(top, "name: again");
  EXPECT_EQ(fivebar::io::parse_robot(top, "top.yaml").error.message,
            "top.yaml:" + top_line + ": name: duplicate key 'name' (first on line " + line_of(top, "name:") + ")");
  std::string entry = text;
  const std::string from = "m3:  {value: 0.40,";
  ASSERT_NE(entry.find(from), std::string::npos);
  entry.replace(entry.find(from), from.size(), "m3:  {value: 0.40, value: 4,");
  const std::string l = line_of(entry, "value: 4,");
  EXPECT_EQ(fivebar::io::parse_robot(entry, "entry.yaml").error.message,
            "entry.yaml:" + l + ": dynamics.m3.value: duplicate key 'value' (first on line " + l + ")");
  EXPECT_EQ(fivebar::io::parse_robot(entry, "entry.yaml").error.field, "dynamics.m3.value");
}
}  // namespace

namespace {
// Overflow and underflow alike are out of range, not "not finite"; subnormals are numbers.
TEST(RobotFile, NumbersOutOfRangeForADoubleAreNamed) {
  const std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  const std::string from = "fs1: {value: 2.94,";
  ASSERT_NE(text.find(from), std::string::npos);
  const std::string line = std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find(from)), '\n'));
  for (const char* v : {"1e-400", "-1e400", "2e-324"}) {
    std::string t = text;
    t.replace(t.find(from), from.size(), std::string("fs1: {value: ") + v + ",");
    EXPECT_EQ(fivebar::io::parse_robot(t, "r.yaml").error.message,
              "r.yaml:" + line + ": dynamics.fs1.value: out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got '" +
                  v + "'");
  }
  std::string t = text;
  t.replace(t.find(from), from.size(), "fs1: {value: 1e-310,");
  const std::string m = fivebar::io::parse_robot(t, "r.yaml").error.message;  // a number, refused for its uncertainty
  EXPECT_NE(m.find("dynamics.fs1.uncertainty: "), std::string::npos) << m;
}
}  // namespace

namespace {
// One rule with problem files (issue 33): a quoted value, or one tagged !!str, is not a number,
// in the limits as everywhere (an unquoted .inf is no limit; a !!str .inf is not).
TEST(RobotFile, AQuotedValueIsNotANumber) {
  const std::string text = read_all(bundled_file("fivebar_ifma.yaml"));
  const std::string line = std::to_string(1 + std::count(text.begin(), text.end(), '\n') + 1);
  for (const auto& [entry, key, shown] :
       {std::tuple<std::string, std::string, std::string>{"task_speed: '1.0'", "limits.task_speed", "a quoted string '1.0'"},
        {"task_speed: \"1.0\"", "limits.task_speed", "a quoted string '1.0'"},
        {"task_speed: !!str 1.0", "limits.task_speed", "a value tagged 'tag:yaml.org,2002:str' '1.0'"},
        {"joint_velocity: ['3', 3]", "limits.joint_velocity[0]", "a quoted string '3'"},
        {"joint_velocity: [!!str .inf, 3]", "limits.joint_velocity[0]", "a value tagged 'tag:yaml.org,2002:str' '.inf'"}}) {
    const std::string t = text + "limits:\n  " + entry + "\n";
    EXPECT_EQ(fivebar::io::parse_robot(t, "r.yaml").error.message,
              "r.yaml:" + line + ": " + key + ": expected a number, got " + shown + " (a quoted value is not a number)");
  }
  const fivebar::Result<Robot, fivebar::io::IoFailure> plain =
      fivebar::io::parse_robot(text + "limits:\n  task_speed: !!float 1.5\n  joint_velocity: [.inf, 3]\n", "r.yaml");
  ASSERT_TRUE(plain.ok()) << plain.error.message;
  EXPECT_EQ(plain.value.limits.task_speed, 1.5);
}
}  // namespace
