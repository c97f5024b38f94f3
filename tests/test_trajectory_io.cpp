// Trajectory files (io/trajectory_file.hpp): CSV and YAML writing, strict reading, atomic writes.
#include <fivebar/io/trajectory_file.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fivebar/io/atomic_file.hpp>
#include <fivebar/io/numbers.hpp>
#include <fivebar/report/plan_file.hpp>
#include "fifo_fixture.hpp"
#include "robot_fixtures.hpp"
#include <fivebar/planner/plan.hpp>

namespace {

namespace fs = std::filesystem;
using fivebar::Plan;
using fivebar::PlanRequest;
using fivebar::Robot;
using fivebar::Sample;
using fivebar::Vec2;
using fivebar::RecordedTrajectory;
using fivebar::io::TrajectoryYamlMeta;
using fivebar::io::WriteFailure;

// read_trajectory's value, failing the test (and returning an empty record) if it refuses the file.
RecordedTrajectory read_ok(const std::string& p) {
  const fivebar::Result<RecordedTrajectory, fivebar::io::IoFailure> r = fivebar::io::read_trajectory(p);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.value;
}
void write_ok(const std::string& p, const std::function<void(std::ostream&)>& writer) {
  const fivebar::Result<void, WriteFailure> w = fivebar::io::write_file_atomic(p, writer);
  EXPECT_TRUE(w.ok()) << w.error.message;
}

testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "'\n  does not contain '" << part << "'";
}

std::uint64_t bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// All 17 fields of a sample, in column order (model as a double).
std::vector<double> fields(const Sample& s) {
  return {static_cast<double>(s.k), s.t, s.x.x(), s.x.y(), s.xd.x(), s.xd.y(), s.xdd.x(), s.xdd.y(), s.q.x(), s.q.y(),
          s.qd.x(), s.qd.y(), s.qdd.x(), s.qdd.y(), s.tau.x(), s.tau.y(), s.tau_friction.x(), s.tau_friction.y(),
          s.cond_a, static_cast<double>(s.model)};
}

// Number of fields, over all samples, whose bits differ (and a message naming the first).
void expect_bit_exact(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  std::string first;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::vector<double> fa = fields(a[i]), fb = fields(b[i]);
    for (size_t c = 0; c < fa.size(); ++c)
      if (bits(fa[c]) != bits(fb[c]) && differ++ == 0)
        first = "sample " + std::to_string(i) + " field " + std::to_string(c);
  }
  EXPECT_EQ(differ, 0) << "first difference: " << first;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

// The plan of the brief (IFMA robot, start (0.1, 0.3), singular (0.0553109645, 0.2), end (0, 0.1))
// sampled at 250 Hz, computed once for all tests.
class TrajectoryIo : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_file_ = std::string(FIVEBAR_BUNDLED_DATA_DIR) + "/fivebar_ifma.yaml";
    robot_ = fivebar::test::load_robot(robot_file_);
    PlanRequest rq;
    rq.start = Vec2(0.1, 0.3);
    rq.singular = Vec2(0.0553109645, 0.2);
    rq.end = Vec2(0.0, 0.1);
    const fivebar::Result<Plan, fivebar::PlanFailure> r = fivebar::plan(robot_, rq);
    plan_ok_ = r.ok();
    plan_error_ = r.error.field + ": " + r.error.message;
    plan_ = r.value;
    if (plan_ok_) fivebar::sample(robot_, plan_.trajectory, 250.0, samples_);
  }

  void SetUp() override {
    ASSERT_TRUE(plan_ok_) << plan_error_;
    ASSERT_GE(samples_.size(), 2u);
    dir_ = fs::temp_directory_path() /
           ("fivebar_trajectory_io_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  TrajectoryYamlMeta meta() const { return TrajectoryYamlMeta{robot_file_, robot_, "0.1.0-test", "", 0, {}}; }
  // The trajectory YAML as fivebar-plan writes it (io's document with the plan's blocks).
  void write_plan_yaml(std::ostream& os) const { fivebar::report::write_plan_yaml(os, meta(), plan_, samples_); }

  std::string csv_text() const {
    std::ostringstream os;
    fivebar::io::write_csv(os, samples_);
    return os.str();
  }
  std::string yaml_text() const {
    std::ostringstream os;
    write_plan_yaml(os);
    return os.str();
  }

  // The message of the refusal to read `text` saved as `name`.
  std::string read_error_of(const std::string& name, const std::string& text) {
    write_text(path(name), text);
    return read_error(path(name));
  }
  static std::string read_error(const std::string& p) {
    const fivebar::Result<RecordedTrajectory, fivebar::io::IoFailure> r = fivebar::io::read_trajectory(p);
    if (r.ok()) {
      ADD_FAILURE() << p << " loaded without error";
      return "";
    }
    return r.error.message;
  }

  // A small valid CSV: header and three rows of the seven required columns.
  static std::string small_csv_rows() { return "0,0,0,0,0,0,0\n0.5,1,2,3,4,5,6\n1,0,0,0,0,0,0\n"; }
  static constexpr const char* kRequired = "t,x,y,xd,yd,xdd,ydd";

  // A minimal valid YAML; line numbers: 1 format, 2 version, 3 columns, 4 samples, 5.. rows.
  static std::string small_yaml(const std::string& rows = "  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0, 0, 0, 0, 0]\n",
                                const std::string& format = "fivebar-trajectory") {
    return "format: " + format + "\nversion: test\ncolumns: [t, x, y, xd, yd, xdd, ydd]\nsamples:\n" + rows;
  }

  static std::string robot_file_;
  static Robot robot_;
  static Plan plan_;
  static bool plan_ok_;
  static std::string plan_error_;
  static std::vector<Sample> samples_;
  fs::path dir_;
};

std::string TrajectoryIo::robot_file_;
Robot TrajectoryIo::robot_;
Plan TrajectoryIo::plan_;
bool TrajectoryIo::plan_ok_ = false;
std::string TrajectoryIo::plan_error_;
std::vector<Sample> TrajectoryIo::samples_;

// ---------------------------------------------------------------------------------------------
// CSV

TEST_F(TrajectoryIo, CsvHeaderIsTheColumnList) {
  const std::string text = csv_text();
  EXPECT_EQ(text.substr(0, text.find('\n')), fivebar::io::kCsvColumns);
  EXPECT_EQ(std::string(fivebar::io::kCsvColumns),
            "k,t,x,y,xd,yd,xdd,ydd,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction,cond_a,model");
}

TEST_F(TrajectoryIo, CsvParsesWithPlainCommaSplit) {
  const std::vector<std::string> lines = split(csv_text(), '\n');
  ASSERT_EQ(lines.size(), samples_.size() + 2);  // header, rows, "" after the final newline
  EXPECT_EQ(lines.back(), "");
  for (size_t i = 1; i + 1 < lines.size(); ++i) {
    EXPECT_EQ(lines[i].find_first_of("\"' \r"), std::string::npos) << lines[i];
    const std::vector<std::string> f = split(lines[i], ',');
    ASSERT_EQ(f.size(), 20u) << lines[i];
    EXPECT_EQ(f[0], std::to_string(i - 1)) << "k is the row index";
    for (size_t c = 0; c < f.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      EXPECT_EQ(*end, '\0') << "line " << i + 1 << " field " << c << ": " << f[c];
      EXPECT_EQ(bits(v), bits(fields(samples_[i - 1])[c])) << "line " << i + 1 << " field " << c;
    }
    EXPECT_TRUE(f[19] == "1" || f[19] == "2") << f[19];
  }
}

TEST_F(TrajectoryIo, CsvRoundTripIsBitExact) {
  const std::string p = path("traj.csv");
  write_ok(p, [&](std::ostream& os) { fivebar::io::write_csv(os, samples_); });
  const RecordedTrajectory t = read_ok(p);
  expect_bit_exact(t.samples, samples_);
  EXPECT_TRUE(t.has_joint_columns);
  EXPECT_TRUE(t.has_torque_columns);
  EXPECT_FALSE(t.polynomial);
  EXPECT_FALSE(t.crossing);
  EXPECT_FALSE(t.working_mode);
  EXPECT_FALSE(t.exact());
}

TEST_F(TrajectoryIo, CsvWithCrlfNoFinalNewlineOrTrailingBlankLinesLoads) {
  std::string crlf;
  for (char ch : csv_text()) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  write_text(path("crlf.csv"), crlf);
  expect_bit_exact(read_ok(path("crlf.csv")).samples, samples_);

  std::string bare = csv_text();
  bare.pop_back();
  write_text(path("bare.csv"), bare);
  expect_bit_exact(read_ok(path("bare.csv")).samples, samples_);

  write_text(path("blank.CSV"), crlf + "\r\n\n  \r\n");
  expect_bit_exact(read_ok(path("blank.CSV")).samples, samples_);
}

TEST_F(TrajectoryIo, UserCsvWithShuffledRequiredColumnsLoads) {
  write_text(path("user.csv"),
             "ydd,t,xd,x,xdd,yd,y\r\n"
             "6,0,3,1,5,4,2\r\n"
             "-6,0.25,-3,-1,-5,-4,-2\r\n"
             "1e-3, 0.5 ,+2,0.125,7E2,-0,3.5");
  const RecordedTrajectory t = read_ok(path("user.csv"));
  ASSERT_EQ(t.samples.size(), 3u);
  EXPECT_FALSE(t.has_joint_columns);
  EXPECT_FALSE(t.has_torque_columns);
  const Sample& s = t.samples[0];
  EXPECT_EQ(s.t, 0.0);
  EXPECT_EQ(s.x, Vec2(1, 2));
  EXPECT_EQ(s.xd, Vec2(3, 4));
  EXPECT_EQ(s.xdd, Vec2(5, 6));
  EXPECT_EQ(s.q, Vec2::Zero());
  EXPECT_EQ(s.model, 1);
  EXPECT_EQ(t.samples[1].x, Vec2(-1, -2));
  const Sample& u = t.samples[2];
  EXPECT_EQ(u.t, 0.5);
  EXPECT_EQ(u.x, Vec2(0.125, 3.5));
  EXPECT_EQ(u.xd, Vec2(2, 0));
  EXPECT_TRUE(std::signbit(u.xd.y()));
  EXPECT_EQ(u.xdd, Vec2(700, 1e-3));
}

TEST_F(TrajectoryIo, CsvWithJointButNoTorqueColumnsLoads) {
  write_text(path("joints.csv"),
             "t,x,y,xd,yd,xdd,ydd,q1,q2,q1d,q2d,q1dd,q2dd\n0,0,0,0,0,0,0,1,2,3,4,5,6\n1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  const RecordedTrajectory t = read_ok(path("joints.csv"));
  EXPECT_TRUE(t.has_joint_columns);
  EXPECT_FALSE(t.has_torque_columns);
  EXPECT_EQ(t.samples[0].qdd, Vec2(5, 6));
}

TEST_F(TrajectoryIo, CondAMayBeInfinite) {
  std::vector<Sample> s(samples_.begin(), samples_.begin() + 3);
  s[1].cond_a = std::numeric_limits<double>::infinity();
  s[1].model = 2;
  std::ostringstream csv, yaml;
  fivebar::io::write_csv(csv, s);
  fivebar::io::write_yaml(yaml, meta(), plan_.trajectory, s);
  write_text(path("inf.csv"), csv.str());
  write_text(path("inf.yaml"), yaml.str());
  expect_bit_exact(read_ok(path("inf.csv")).samples, s);
  expect_bit_exact(read_ok(path("inf.yaml")).samples, s);
}

// ---------------------------------------------------------------------------------------------
// CSV errors

TEST_F(TrajectoryIo, UnreadableFileIsReported) {
  const std::string p = path("missing.csv");
  const std::string e = read_error(p);
  EXPECT_EQ(e.rfind(p + ": cannot open file: ", 0), 0u) << e;
  EXPECT_TRUE(Contains(e, "No such file"));

  fs::create_directory(path("dir.csv"));
  EXPECT_TRUE(Contains(read_error(path("dir.csv")), "dir.csv: is a directory"));
}

// A FIFO (what `<(cat f)` passes, here named for its format) is read like a file.
TEST_F(TrajectoryIo, FifosAreRead) {
  for (const char* name : {"fifo.csv", "fifo.yaml"}) {
    const std::string p = path(name);
    const std::string text = std::string(name) == "fifo.csv" ? csv_text() : yaml_text();
    const auto r = fivebar::test::through_fifo(p, text, [&] { return fivebar::io::read_trajectory(p); });
    ASSERT_TRUE(r.ok()) << r.error.message;
    expect_bit_exact(r.value.samples, samples_);
  }
  fs::create_directory(path("dir.yaml"));
  EXPECT_EQ(read_error(path("dir.yaml")), path("dir.yaml") + ": is a directory, not a trajectory file");
}

// Bytes no text file has are refused with the line and the column; a device (here /dev/zero named
// .csv) is refused at its first byte, in bounded time and memory.
TEST_F(TrajectoryIo, BytesThatAreNotTextAreRefused) {
  std::string csv = csv_text();
  const size_t line3 = csv.find('\n', csv.find('\n') + 1) + 1;
  csv[line3 + 2] = '\0';
  EXPECT_EQ(read_error_of("nul.csv", csv), path("nul.csv") + ":3: NUL byte (column 3); not a text file");
  std::string yaml = small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0, 0, 0, \x7f, 0]\n");
  EXPECT_EQ(read_error_of("del.yaml", yaml), path("del.yaml") + ":6: control character \\x7f (column 21); not a text file");
  const auto t = fivebar::io::parse_trajectory("t,x\x01", fivebar::io::TrajectoryFormat::csv, "text.csv");
  EXPECT_EQ(t.error.message, "text.csv:1: control character \\x01 (column 4); not a text file");
  EXPECT_EQ(t.error.kind, fivebar::io::IoFailure::syntax_error);
  fs::create_symlink("/dev/zero", path("zero.csv"));
  EXPECT_EQ(read_error(path("zero.csv")), path("zero.csv") + ":1: NUL byte (column 1); not a text file");
}

// At most kMaxTrajectorySamples rows, the planner's own bound: refused at the first row too many,
// before any is parsed (a 1 GiB file of short rows would otherwise hold ~30 million samples).
TEST(TrajectoryRows, AtMostTheMostThePlannerWrites) {
  using fivebar::io::kMaxTrajectorySamples;
  std::string csv = std::string(fivebar::io::kCsvColumns) + "\n";
  csv.reserve(csv.size() + 2 * (kMaxTrajectorySamples + 1));
  for (size_t i = 0; i <= kMaxTrajectorySamples; ++i) csv += "x\n";
  const auto t = fivebar::io::parse_trajectory(csv, fivebar::io::TrajectoryFormat::csv, "many.csv");
  EXPECT_EQ(t.error.message, "many.csv:" + std::to_string(kMaxTrajectorySamples + 2) + ": more than " +
                                 std::to_string(kMaxTrajectorySamples) +
                                 " samples, the most a trajectory file may hold (docs/input.md \"Bad input\")");
  csv.resize(csv.size() - 2);  // exactly the bound: the rows are read (and the first is refused as a row)
  EXPECT_NE(fivebar::io::parse_trajectory(csv, fivebar::io::TrajectoryFormat::csv, "many.csv").error.message.find(":2: "),
            std::string::npos);
}

// A value shown in a message has its control characters escaped: one printable line.
TEST_F(TrajectoryIo, MessagesAreOnePrintableLine) {
  const std::string e = read_error_of("fmt.yaml", "format: \"fivebar\\ttrajectory\\n\\e[2J\"\n" + small_yaml().substr(small_yaml().find('\n') + 1));
  EXPECT_EQ(e, path("fmt.yaml") + ":1: format: expected 'fivebar-trajectory', got a quoted string 'fivebar\\ttrajectory\\n\\x1b[2J'");
}

// Duplicate keys at any level of a trajectory YAML (yaml-cpp would keep one silently).
TEST_F(TrajectoryIo, YamlDuplicateKeysAreRefused) {
  EXPECT_EQ(read_error_of("version.yaml", small_yaml() + "version: again\n"),
            path("version.yaml") + ":7: version: duplicate key 'version' (first on line 2)");
  EXPECT_EQ(read_error_of("samples.yaml", small_yaml() + "samples:\n  - [2, 0, 0, 0, 0, 0, 0]\n"),
            path("samples.yaml") + ":7: samples: duplicate key 'samples' (first on line 4)");
  EXPECT_EQ(read_error_of("cross.yaml", small_yaml() + "crossing: {time: 0.5, time: 0.6, start_assembly: 1, end_assembly: -1}\n"),
            path("cross.yaml") + ":7: crossing.time: duplicate key 'time' (first on line 7)");
  // Deep in our own file: the robot's geometry.
  std::string y = yaml_text();
  const size_t at = y.find("\n    l1: ");
  ASSERT_NE(at, std::string::npos);
  y.insert(at, "\n    a: 1");
  const int first = static_cast<int>(std::count(y.begin(), y.begin() + static_cast<long>(y.find("\n    a: "))+ 1, '\n')) + 1;
  EXPECT_EQ(read_error_of("robot.yaml", y), path("robot.yaml") + ":" + std::to_string(first + 1) +
                                                ": robot.geometry.a: duplicate key 'a' (first on line " +
                                                std::to_string(first) + ")");
}

// Only the keys the writers write; each section type-checked; the robot checked as a robot file.
TEST_F(TrajectoryIo, YamlIsStrict) {
  EXPECT_EQ(read_error_of("key.yaml", small_yaml() + "speed: 3\n"),
            path("key.yaml") + ":7: speed: unknown key 'speed' (allowed: format, version, robot, rate, controller, "
                               "request, polynomial, crossing, check, optimization, robustness, peaks, columns, samples)");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string y = yaml_text();
    const size_t at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
    return y;
  };
  auto line_of = [](const std::string& y, const std::string& what) {
    return std::to_string(1 + std::count(y.begin(), y.begin() + static_cast<long>(y.find(what)), '\n'));
  };
  struct Case {
    const char* from;
    const char* to;
    const char* at;    // text of the line the refusal names
    const char* want;  // after "<path>:<line>: "
  } cases[] = {
      {"\n    l1: 0.21299999999999999\n", "\n    l1: -0.213\n", "l1: -0.213", "robot.geometry.l1: must be > 0, got '-0.213'"},
      {"\n  working_mode: +-\n", "\n  working_mode: sideways\n", "working_mode: sideways",
       "robot.working_mode: unknown working mode 'sideways' (accepted: elbows-out, elbows-in, +-, -+, ++, --)"},
      {"\n    m3: 0.40000000000000002\n", "\n    m3: 0.4\n    m4: 1\n", "m4: 1",
       "robot.dynamics.m4: unknown key 'm4' (allowed: m3, zz1, zz2, fs1, fs2, fv1, fv2)"},
      {"\n    m3: 0.40000000000000002\n", "\n    m3: {value: 0.4}\n", "m3: {", "robot.dynamics.m3: expected a number, got a map"},
      {"\n    sensing_rate: 1000\n", "\n    sensing_rate: 1100\n", "sensing_rate: 1100",
       "robot.control.sensing_rate: sensing_rate = 1100 must be an integer multiple, 1 to 64 times, of control_rate = 250"},
      {"\n  vanish: 2\n", "\n  vanish: 2.0\n", "vanish: 2.0", "request.vanish: expected a whole number, got '2.0'"},
      {"\n  rest_acceleration: true\n", "\n  rest_acceleration: no\n", "rest_acceleration: no",
       "request.rest_acceleration: expected true or false, got 'no'"},
      {"\n  start: [", "\n  begin: [", "begin: [", "request.begin: unknown key 'begin'"},
      {"\n  crossings: 1\n", "\n  crossings: one\n", "crossings: one", "check.crossings: expected a number, got 'one'"},
      {"\n  tau1: ", "\n  tau1: 1\n  tau3: ", "tau3: ", "peaks.tau3: unknown key 'tau3' (allowed: tau1, tau2, q1d, q2d)"},
      {"\n  tau1: ", "\n  tau1: -1 #", "tau1: -1", "peaks.tau1: must be >= 0 (a peak of |.|), got '-1'"},
      {"\n  form: ", "\n  shape: ", "shape: ", "polynomial.shape: unknown key 'shape' (allowed: form, ts, T, tf, x, y)"},
      {"\n  end_assembly: -1\n", "\n  end_assembly: -1\n  sign: 1\n", "sign: 1", "crossing.sign: unknown key 'sign'"},
  };
  for (const Case& c : cases) {
    const std::string y = replaced(c.from, c.to);
    EXPECT_TRUE(Contains(read_error_of("strict.yaml", y), path("strict.yaml") + ":" + line_of(y, c.at) + ": " + c.want));
  }
  // A robot built in code has no file: "" is kept.
  {
    std::ostringstream os;
    fivebar::io::write_yaml(os, TrajectoryYamlMeta{"", robot_, "0.1.0-test", "", 0, {}}, plan_.trajectory, samples_);
    write_text(path("nofile.yaml"), os.str());
    expect_bit_exact(read_ok(path("nofile.yaml")).samples, samples_);
  }
  // The line is the key's: for the robot's l1.
  const std::string y = replaced("\n    l1: 0.21299999999999999\n", "\n    l1: -0.213\n");
  EXPECT_EQ(read_error_of("l1.yaml", y), path("l1.yaml") + ":" + line_of(y, "    l1: -0.213") +
                                             ": robot.geometry.l1: must be > 0, got '-0.213'");
}

// A recorded polynomial must reproduce the samples (x, y within 1e-9 m); the refusal names the
// sample, its time and by how much it is off.
TEST_F(TrajectoryIo, YamlPolynomialMustAgreeWithTheSamples) {
  const std::string poly = "polynomial:\n  ts: 0.5\n  T: 0.5\n  tf: 1\n  x: [0]\n  y: [0]\n";
  EXPECT_TRUE(fivebar::io::parse_trajectory(small_yaml() + poly, fivebar::io::TrajectoryFormat::yaml).ok());
  EXPECT_TRUE(fivebar::io::parse_trajectory(small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 1e-10, 0, 0, 0, 0, 0]\n") + poly,
                                            fivebar::io::TrajectoryFormat::yaml).ok());
  EXPECT_EQ(read_error_of("off.yaml", small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0.5, 0, 0, 0, 0]\n") + poly),
            path("off.yaml") + ":6: samples[1]: y = 0.5 m at t = 1 s, but the polynomial gives 0 m (off by 0.5 m, "
                               "more than the 1e-09 m of 17-digit rounding)");
  EXPECT_EQ(read_error_of("late.yaml", small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [2, 0, 0, 0, 0, 0, 0]\n") + poly),
            path("late.yaml") + ":6: samples[1]: t = 2 s lies outside the polynomial's [0, tf = 1] s");
  // Our own file with one sample moved by 1 µm.
  std::vector<Sample> s = samples_;
  s[3].x.x() += 1e-6;
  std::ostringstream os;
  fivebar::io::write_yaml(os, meta(), plan_.trajectory, s);
  const std::string e = read_error_of("moved.yaml", os.str());
  EXPECT_TRUE(Contains(e, ": samples[3]: x = ")) << e;
  EXPECT_TRUE(Contains(e, " m at t = 0.012 s, but the polynomial gives ")) << e;
  EXPECT_TRUE(Contains(e, " m (off by 1.00")) << e;
}

// Underflow is out of range as overflow is, in CSV rows, YAML rows and YAML keys.
TEST_F(TrajectoryIo, NumbersOutOfRangeForADoubleAreNamed) {
  const std::string r = " out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got ";
  EXPECT_EQ(read_error_of("under.csv", std::string(kRequired) + "\n0,0,0,0,0,0,0\n1,1e-400,0,0,0,0,0\n"),
            path("under.csv") + ":3: column 'x':" + r + "'1e-400'");
  EXPECT_EQ(read_error_of("under.yaml", small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, -1e-400, 0, 0, 0, 0]\n")),
            path("under.yaml") + ":6: samples[1]: column 'y':" + r + "'-1e-400'");
  EXPECT_EQ(read_error_of("over.yaml", small_yaml() + "request:\n  t_cross: 1e400\n"),
            path("over.yaml") + ":8: request.t_cross:" + r + "'1e400'");
  EXPECT_EQ(read_error_of("check.yaml", small_yaml() + "check:\n  min_margin: 1e-999\n"),
            path("check.yaml") + ":8: check.min_margin:" + r + "'1e-999'");
}

TEST_F(TrajectoryIo, UnknownExtensionIsReported) {
  const std::string e = read_error_of("traj.txt", csv_text());
  EXPECT_TRUE(Contains(e, "traj.txt: unknown extension '.txt'"));
  EXPECT_TRUE(Contains(e, ".csv, .yaml or .yml"));
}

// A name without an extension (a pipe) is read by content: CSV when the first line starts "t,".
TEST_F(TrajectoryIo, NoExtensionIsReadByContent) {
  write_text(path("csv_noext"), csv_text());
  write_text(path("yaml_noext"), small_yaml());
  fivebar::io::TrajectoryFormat f = fivebar::io::TrajectoryFormat::yaml;
  const auto c = fivebar::io::read_trajectory(path("csv_noext"), &f);
  ASSERT_TRUE(c.ok()) << c.error.message;
  EXPECT_EQ(f, fivebar::io::TrajectoryFormat::csv);
  const auto y = fivebar::io::read_trajectory(path("yaml_noext"), &f);
  ASSERT_TRUE(y.ok()) << y.error.message;
  EXPECT_EQ(f, fivebar::io::TrajectoryFormat::yaml);
  write_text(path("same.csv"), csv_text());
  EXPECT_EQ(c.value.samples.size(), read_ok(path("same.csv")).samples.size());
}

TEST_F(TrajectoryIo, EmptyCsvIsReported) {
  EXPECT_TRUE(Contains(read_error_of("empty.csv", ""), "empty.csv: file is empty"));
  EXPECT_TRUE(Contains(read_error_of("blank.csv", "\n\r\n"), "blank.csv: file is empty"));
}

TEST_F(TrajectoryIo, CsvMissingHeaderIsReported) {
  const std::string e = read_error_of("nohead.csv", small_csv_rows());
  EXPECT_TRUE(Contains(e, "nohead.csv:1: missing header"));
  EXPECT_TRUE(Contains(e, "expected column names"));
  EXPECT_TRUE(Contains(read_error_of("blankhead.csv", "\n" + std::string(kRequired) + "\n" + small_csv_rows()),
              "blankhead.csv:1: missing header: the first line is empty"));
}

TEST_F(TrajectoryIo, CsvMissingRequiredColumnIsReported) {
  const std::string e = read_error_of("noxd.csv", "t,x,y,yd,xdd,ydd\n0,0,0,0,0,0\n1,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "noxd.csv:1: missing required column 'xd'"));
  EXPECT_TRUE(Contains(e, "t,x,y,xd,yd,xdd,ydd"));
}

TEST_F(TrajectoryIo, CsvIncompleteColumnGroupIsReported) {
  std::string e = read_error_of("joints.csv", std::string(kRequired) + ",q1,q2,q1d,q1dd\n");
  EXPECT_TRUE(Contains(e, "joints.csv:1: incomplete joint columns"));
  EXPECT_TRUE(Contains(e, "'q2d', 'q2dd' missing"));
  e = read_error_of("torques.csv", std::string(kRequired) + ",tau1,tau2,model\n");
  EXPECT_TRUE(Contains(e, "torques.csv:1: incomplete torque columns"));
  EXPECT_TRUE(Contains(e, "'cond_a' missing"));
}

TEST_F(TrajectoryIo, CsvDuplicateOrUnknownColumnIsReported) {
  std::string e = read_error_of("dup.csv", "t,x,y,xd,yd,x,xdd,ydd\n");
  EXPECT_TRUE(Contains(e, "dup.csv:1: duplicate column 'x' (columns 2 and 6)"));
  e = read_error_of("unknown.csv", "t,x,y,xd,yd,xdd,ydd,z\n");
  EXPECT_TRUE(Contains(e, "unknown.csv:1: unknown column 'z' (column 8"));
  e = read_error_of("emptyname.csv", "t,x,y,,xd,yd,xdd,ydd\n");
  EXPECT_TRUE(Contains(e, "emptyname.csv:1: column 4 has an empty name"));
}

// k is the sample index (t = k / 250 here, the last row at tf); tau_friction is the friction part
// of tau, Fv q̇ + Fs tanh(q̇ / ε) (eq. 24), recomputed here from the robot's parameters; the rest of
// tau is the friction-free inverse dynamics (the same robot with Fv = Fs = 0).
TEST_F(TrajectoryIo, CsvIndexAndFrictionColumns) {
  Robot frictionless = robot_;
  frictionless.dynamics.fv1 = frictionless.dynamics.fv2 = frictionless.dynamics.fs1 = frictionless.dynamics.fs2 = 0;
  const RecordedTrajectory back = fivebar::io::parse_trajectory(csv_text(), fivebar::io::TrajectoryFormat::csv).value;
  ASSERT_TRUE(back.has_friction_columns);
  ASSERT_EQ(back.samples.size(), samples_.size());
  const fivebar::DynamicParams& d = robot_.dynamics;
  const double eps = robot_.control.coulomb_smoothing;
  double peak_friction = 0;
  for (size_t i = 0; i < samples_.size(); ++i) {
    const Sample& s = back.samples[i];
    EXPECT_EQ(s.k, static_cast<long>(i));
    EXPECT_EQ(s.t, static_cast<double>(i) / 250.0);
    const Vec2 f(d.fv1 * s.qd.x() + d.fs1 * std::tanh(s.qd.x() / eps), d.fv2 * s.qd.y() + d.fs2 * std::tanh(s.qd.y() / eps));
    EXPECT_LE((s.tau_friction - f).cwiseAbs().maxCoeff(), 1e-12) << s.t;
    Sample bare;
    ASSERT_TRUE(fivebar::sample_at(frictionless, plan_.trajectory, s.t, bare));
    if (bare.model == s.model) {
      EXPECT_LE((s.tau - s.tau_friction - bare.tau).cwiseAbs().maxCoeff(), 1e-9) << s.t;
    }
    peak_friction = std::max(peak_friction, s.tau_friction.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(peak_friction, 2.0);  // N·m: most of the torque on this robot (README "CSV columns")
}

// --columns: presets and lists, in the order given; unknown or repeated names refused.
TEST_F(TrajectoryIo, CsvColumnChoice) {
  using fivebar::io::parse_csv_columns;
  EXPECT_EQ(parse_csv_columns("all").value.header(), fivebar::io::kCsvColumns);
  EXPECT_EQ(parse_csv_columns("joints").value.header(), "k,t,q1,q2,q1d,q2d,q1dd,q2dd,tau1,tau2,tau1_friction,tau2_friction");
  EXPECT_EQ(parse_csv_columns("task").value.header(), "k,t,x,y,xd,yd,xdd,ydd");
  EXPECT_EQ(parse_csv_columns("tau2, t,q1").value.header(), "tau2,t,q1");
  EXPECT_EQ(parse_csv_columns("t,speed").error.message, "'speed' is not a column (all, joints, task, or names from " +
                                                            std::string(fivebar::io::kCsvColumns) + ")");
  EXPECT_EQ(parse_csv_columns("t,q1,t").error.message, "'t' is named twice");
  EXPECT_EQ(parse_csv_columns("t,q1,t").error.field, "columns");
  // A task export reads back with the same task values; a joint-only one is refused with the reason.
  std::ostringstream task, joints;
  fivebar::io::write_csv(task, samples_, parse_csv_columns("task").value);
  const RecordedTrajectory t = fivebar::io::parse_trajectory(task.str(), fivebar::io::TrajectoryFormat::csv).value;
  ASSERT_EQ(t.samples.size(), samples_.size());
  EXPECT_FALSE(t.has_joint_columns);
  for (size_t i = 0; i < samples_.size(); ++i) EXPECT_EQ(t.samples[i].xdd, samples_[i].xdd);
  fivebar::io::write_csv(joints, samples_, parse_csv_columns("joints").value);
  EXPECT_TRUE(Contains(read_error_of("joints.csv", joints.str()),
                       "missing required column 'x' (required: t,x,y,xd,yd,xdd,ydd; a joint-only export"));
}

// k, when given, is a whole number that increases (rows may start anywhere: a cut file).
TEST_F(TrajectoryIo, CsvIndexIsChecked) {
  const std::string head = "k," + std::string(kRequired) + "\n";
  EXPECT_TRUE(fivebar::io::parse_trajectory(head + "5,0,0,0,0,0,0,0\n7,1,0,0,0,0,0,0\n", fivebar::io::TrajectoryFormat::csv).ok());
  EXPECT_TRUE(Contains(read_error_of("k.csv", head + "5,0,0,0,0,0,0,0\n5,1,0,0,0,0,0,0\n"),
                       "k.csv:3: column 'k': index 5 is not greater than the previous sample's 5"));
  EXPECT_TRUE(Contains(read_error_of("kf.csv", head + "0.5,0,0,0,0,0,0,0\n1,1,0,0,0,0,0,0\n"),
                       "kf.csv:2: column 'k': must be a whole number >= 0 (the sample index), got '0.5'"));
  EXPECT_TRUE(Contains(read_error_of("fr.csv", "tau1_friction," + std::string(kRequired) + "\n0,0,0,0,0,0,0,0\n"),
                       "incomplete friction torque columns: 'tau1_friction' present but 'tau2_friction' missing"));
}

TEST_F(TrajectoryIo, TruncatedCsvIsReported) {
  std::string text = csv_text();
  text.resize(text.size() - 40);  // cut into the last row
  const std::string e = read_error_of("cut.csv", text);
  const std::string last_line = std::to_string(samples_.size() + 1);
  EXPECT_TRUE(Contains(e, "cut.csv:" + last_line + ": row has "));
  EXPECT_TRUE(Contains(e, "expected 20 (truncated"));
}

TEST_F(TrajectoryIo, CsvEmptyLineInsideDataIsReported) {
  const std::string e = read_error_of("gap.csv", std::string(kRequired) + "\n0,0,0,0,0,0,0\n\n1,0,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "gap.csv:3: empty line among the samples"));
}

TEST_F(TrajectoryIo, CsvFieldThatIsNotANumberIsReported) {
  const std::string head = std::string(kRequired) + "\n0,0,0,0,0,0,0\n";
  std::string e = read_error_of("word.csv", head + "1,abc,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "word.csv:3: column 'x': expected a number, got 'abc'"));
  e = read_error_of("empty_field.csv", head + "1,0,,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "empty_field.csv:3: column 'y': expected a number, got ''"));
  e = read_error_of("hex.csv", head + "1,0,0,0x10,0,0,0\n");
  EXPECT_TRUE(Contains(e, "hex.csv:3: column 'xd': expected a number, got '0x10'"));
  e = read_error_of("quoted.csv", head + "1,0,0,0,\"2\",0,0\n");
  EXPECT_TRUE(Contains(e, "quoted.csv:3: column 'yd': expected a number"));
  e = read_error_of("huge.csv", head + "1,0,0,0,0,1e999,0\n");
  EXPECT_TRUE(Contains(e, "huge.csv:3: column 'xdd': out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got '1e999'"));
}

TEST_F(TrajectoryIo, CsvNonFiniteValueIsReported) {
  const std::string head = std::string(kRequired) + "\n0,0,0,0,0,0,0\n";
  EXPECT_TRUE(Contains(read_error_of("nan.csv", head + "1,0,0,0,0,0,nan\n"),
              "nan.csv:3: column 'ydd': must be finite, got 'nan'"));
  EXPECT_TRUE(Contains(read_error_of("inf.csv", head + "1,-inf,0,0,0,0,0\n"),
              "inf.csv:3: column 'x': must be finite, got '-inf'"));
  EXPECT_TRUE(Contains(read_error_of("tinf.csv", head + "inf,0,0,0,0,0,0\n"),
              "tinf.csv:3: column 't': must be finite"));
  // Only cond_a may be +inf; never NaN or negative.
  const std::string full = std::string(fivebar::io::kCsvColumns) + "\n";
  EXPECT_TRUE(Contains(read_error_of("cond.csv", full + "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,nan,1\n"),
              "cond.csv:2: column 'cond_a': must be a number >= 0 or inf, got 'nan'"));
  EXPECT_TRUE(Contains(read_error_of("model.csv", full + "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,3\n"),
              "model.csv:2: column 'model': must be 1 (full model) or 2 (reduced model), got '3'"));
}

TEST_F(TrajectoryIo, CsvNonIncreasingTimeIsReported) {
  const std::string head = std::string(kRequired) + "\n0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n";
  std::string e = read_error_of("same.csv", head + "0.5,0,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "same.csv:4: column 't': time 0.5 is not greater than the previous sample's 0.5"));
  e = read_error_of("back.csv", head + "0.25,0,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(e, "back.csv:4: column 't': time 0.25 is not greater"));
}

TEST_F(TrajectoryIo, CsvWithFewerThanTwoRowsIsReported) {
  EXPECT_TRUE(Contains(read_error_of("one.csv", std::string(kRequired) + "\n0,0,0,0,0,0,0\n"),
              "one.csv: has 1 sample, need at least 2"));
  EXPECT_TRUE(Contains(read_error_of("none.csv", std::string(kRequired) + "\n"),
              "none.csv: has 0 samples, need at least 2"));
}

// ---------------------------------------------------------------------------------------------
// YAML

TEST_F(TrajectoryIo, YamlRoundTripIsBitExact) {
  const std::string p = path("traj.yaml");
  write_ok(p, [&](std::ostream& os) { write_plan_yaml(os); });
  const RecordedTrajectory t = read_ok(p);
  expect_bit_exact(t.samples, samples_);
  EXPECT_TRUE(t.has_joint_columns);
  EXPECT_TRUE(t.has_torque_columns);
  const std::optional<fivebar::Trajectory> exact = t.exact();
  ASSERT_TRUE(exact);
  ASSERT_TRUE(t.crossing);
  ASSERT_TRUE(t.working_mode);
  EXPECT_EQ(*t.working_mode, plan_.trajectory.mode);
  const fivebar::CrossingPolynomial& a = exact->poly;
  const fivebar::CrossingPolynomial& b = plan_.trajectory.poly;
  EXPECT_EQ(bits(a.ts), bits(b.ts));
  EXPECT_EQ(bits(a.tscale), bits(b.tscale));
  EXPECT_EQ(bits(a.tf), bits(b.tf));
  ASSERT_EQ(a.cx.size(), b.cx.size());
  ASSERT_EQ(a.cy.size(), b.cy.size());
  for (Eigen::Index k = 0; k < a.cx.size(); ++k) {
    EXPECT_EQ(bits(a.cx[k]), bits(b.cx[k])) << "x coefficient " << k;
    EXPECT_EQ(bits(a.cy[k]), bits(b.cy[k])) << "y coefficient " << k;
  }
  const fivebar::Crossing& c = t.crossing.value(), &pc = plan_.trajectory.crossing;
  EXPECT_EQ(c.time, plan_.request.t_cross);
  EXPECT_EQ(c.start_assembly, pc.start_assembly);
  EXPECT_EQ(c.end_assembly, pc.end_assembly);
  EXPECT_NE(c.start_assembly, c.end_assembly);
  EXPECT_EQ(bits(c.null_direction.x()), bits(pc.null_direction.x()));
  EXPECT_EQ(bits(c.null_direction.y()), bits(pc.null_direction.y()));

  const std::string yml = path("traj.yml");
  fs::copy_file(p, yml);
  expect_bit_exact(read_ok(yml).samples, samples_);
}

TEST_F(TrajectoryIo, IoYamlAloneCarriesTheTrajectory) {
  // io's writer without the plan's blocks: the trajectory value round-trips, request and check are absent.
  std::ostringstream os;
  fivebar::io::write_yaml(os, meta(), plan_.trajectory, samples_);
  EXPECT_FALSE(Contains(os.str(), "\nrequest:\n"));
  EXPECT_FALSE(Contains(os.str(), "\ncheck:\n"));
  write_text(path("io.yaml"), os.str());
  const std::optional<fivebar::Trajectory> t = read_ok(path("io.yaml")).exact();
  ASSERT_TRUE(t);
  EXPECT_EQ(t->mode, plan_.trajectory.mode);
  EXPECT_EQ(t->crossing.time, plan_.trajectory.crossing.time);
  EXPECT_EQ(t->crossing.end_assembly, plan_.trajectory.crossing.end_assembly);
  EXPECT_EQ(bits(t->poly.cx[3]), bits(plan_.trajectory.poly.cx[3]));
}

TEST_F(TrajectoryIo, YamlPolynomialReproducesSamples) {
  write_text(path("poly.yaml"), yaml_text());
  const RecordedTrajectory t = read_ok(path("poly.yaml"));
  ASSERT_TRUE(t.polynomial);
  for (const Sample& s : t.samples) {
    Vec2 x, v, a;
    t.polynomial->evaluate(s.t, x, v, a);
    EXPECT_LE((x - s.x).cwiseAbs().maxCoeff(), 1e-12) << "t = " << s.t;
    EXPECT_LE((v - s.xd).cwiseAbs().maxCoeff(), 1e-12) << "t = " << s.t;
    EXPECT_LE((a - s.xdd).cwiseAbs().maxCoeff(), 1e-12) << "t = " << s.t;
  }
}

TEST_F(TrajectoryIo, YamlDocumentHasTheDescribedKeys) {
  const std::string y = yaml_text();
  EXPECT_EQ(y.rfind("format: fivebar-trajectory\nversion: 0.1.0-test\n", 0), 0u) << y.substr(0, 200);
  for (const char* key :
       {"\nrobot:\n", "  file: ", "  name: IFMA five-bar\n", "  geometry:\n", "  dynamics:\n", "  control:\n",
        "coulomb_smoothing: 0.050000000000000003\n", "\nrequest:\n", "  singular_snapped_by: ",
        "  criterion: wp-zero\n", "  vanish: 2\n", "  degree: 10\n", "  rest_acceleration: true\n",
        "\npolynomial:\n", "  form: \"x(t) = sum_k c_k ((t - ts)/T)^k\"\n", "  T: 0.5\n", "  tf: 1\n",
        "\ncrossing:\n", "  time: 0.5\n", "  null_direction: [", "\ncheck:\n", "  crossings: 1\n", "  min_margin: ",
        "\npeaks:\n", "  tau1: ", "  q2d: ", "\ncolumns: [k, t, x, y, xd, yd, xdd, ydd, q1, q2, q1d, q2d, q1dd, q2dd, "
                                              "tau1, tau2, tau1_friction, tau2_friction, cond_a, model]\n",
        "\nsamples:\n  - [0, 0, "})
    EXPECT_TRUE(Contains(y, key));
  EXPECT_TRUE(Contains(y, robot_file_));
  EXPECT_TRUE(Contains(y, "  start: [0.10000000000000001, 0.29999999999999999]\n"));
  // Peaks are the largest magnitudes over the samples.
  double tau1 = 0;
  for (const Sample& s : samples_) tau1 = std::max(tau1, std::abs(s.tau.x()));
  char buf[64];
  std::snprintf(buf, sizeof buf, "  tau1: %.17g\n", tau1);
  EXPECT_TRUE(Contains(y, buf));
  // One flow sequence per sample.
  size_t rows = 0;
  for (size_t pos = 0; (pos = y.find("\n  - [", pos)) != std::string::npos; ++pos) ++rows;
  EXPECT_EQ(rows, samples_.size());
}

TEST_F(TrajectoryIo, MinimalYamlLoads) {
  write_text(path("min.yaml"), small_yaml());
  const RecordedTrajectory t = read_ok(path("min.yaml"));
  EXPECT_EQ(t.samples.size(), 2u);
  EXPECT_FALSE(t.has_joint_columns);
  EXPECT_FALSE(t.has_torque_columns);
  EXPECT_FALSE(t.polynomial);
  EXPECT_FALSE(t.crossing);
  write_text(path("req.yaml"), small_yaml() + "request:\n  t_cross: 0.25\n");
  ASSERT_TRUE(read_ok(path("req.yaml")).crossing);
  EXPECT_EQ(read_ok(path("req.yaml")).crossing->time, 0.25);
  EXPECT_EQ(read_ok(path("req.yaml")).crossing->start_assembly, 0);
}

// ---------------------------------------------------------------------------------------------
// YAML errors

TEST_F(TrajectoryIo, YamlWrongFormatTagIsReported) {
  EXPECT_TRUE(Contains(read_error_of("fmt.yaml", small_yaml(std::string("  - [0, 0, 0, 0, 0, 0, 0]\n"), "other")),
              "fmt.yaml:1: format: expected 'fivebar-trajectory', got 'other'"));
  std::string y = yaml_text();
  y.replace(0, std::string("format: fivebar-trajectory").size(), "format: fivebar-robot");
  EXPECT_TRUE(Contains(read_error_of("fmt2.yaml", y), "fmt2.yaml:1: format: expected 'fivebar-trajectory'"));
  EXPECT_TRUE(Contains(read_error_of("list.yaml", "- 1\n- 2\n"), "list.yaml:1: expected a map"));
  EXPECT_TRUE(Contains(read_error_of("empty.yaml", ""), "empty.yaml: file is empty"));
}

TEST_F(TrajectoryIo, YamlMissingKeysAreReported) {
  EXPECT_TRUE(Contains(read_error_of("nosamples.yaml", "format: fivebar-trajectory\nversion: x\ncolumns: [t, x, y, xd, yd, xdd, ydd]\n"),
              "nosamples.yaml:1: missing required key 'samples'"));
  EXPECT_TRUE(Contains(read_error_of("nocols.yaml", "format: fivebar-trajectory\nversion: x\nsamples: []\n"),
              "nocols.yaml:1: missing required key 'columns'"));
  EXPECT_TRUE(Contains(read_error_of("noformat.yaml", "version: x\n"), "noformat.yaml:1: missing required key 'format'"));
  EXPECT_TRUE(Contains(read_error_of("nopolyT.yaml", small_yaml() + "polynomial:\n  ts: 0.5\n  tf: 1\n  x: [0]\n  y: [0]\n"),
              "nopolyT.yaml:8: polynomial: missing required key 'T'"));
  EXPECT_TRUE(Contains(read_error_of("nocross.yaml", small_yaml() + "crossing:\n  time: 0.5\n  end_assembly: 1\n"),
              "nocross.yaml:8: crossing: missing required key 'start_assembly'"));
  EXPECT_TRUE(Contains(read_error_of("degrees.yaml",
                            small_yaml() + "polynomial:\n  ts: 0.5\n  T: 0.5\n  tf: 1\n  x: [0, 1]\n  y: [0]\n"),
              "degrees.yaml:12: polynomial.y: has 1 coefficients, polynomial.x has 2"));
  EXPECT_TRUE(Contains(read_error_of("badcol.yaml", "format: fivebar-trajectory\nversion: x\ncolumns: [t, x, y, xd, yd, xdd]\n"
                                           "samples: []\n"),
              "badcol.yaml:3: missing required column 'ydd'"));
}

TEST_F(TrajectoryIo, YamlRowOfWrongLengthIsReported) {
  const std::string e =
      read_error_of("short.yaml", small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0, 0, 0, 0]\n"));
  EXPECT_TRUE(Contains(e, "short.yaml:6: samples[1]: has 6 values, expected 7"));
  EXPECT_TRUE(Contains(read_error_of("scalar.yaml", small_yaml("  - [0, 0, 0, 0, 0, 0, 0]\n  - 5\n")),
              "scalar.yaml:6: samples[1]: expected a sequence of 7 numbers"));

  // Our own file with one value removed from the third row.
  std::string y = yaml_text();
  const size_t row = y.find("\n  - [", y.find("\n  - [", y.find("\nsamples:")) + 1);
  const size_t comma = y.find(", ", row);
  const size_t next = y.find(", ", comma + 2);
  y.erase(comma, next - comma);
  const int line = static_cast<int>(std::count(y.begin(), y.begin() + static_cast<long>(row) + 1, '\n')) + 1;
  EXPECT_TRUE(Contains(read_error_of("ours.yaml", y),
              "ours.yaml:" + std::to_string(line) + ": samples[1]: has 19 values, expected 20"));
}

TEST_F(TrajectoryIo, YamlNumericChecksApply) {
  const std::string row0 = "  - [0, 0, 0, 0, 0, 0, 0]\n";
  EXPECT_TRUE(Contains(read_error_of("nan.yaml", small_yaml(row0 + "  - [1, .nan, 0, 0, 0, 0, 0]\n")),
              "nan.yaml:6: samples[1]: column 'x': must be finite, got '.nan'"));
  EXPECT_TRUE(Contains(read_error_of("inf.yaml", small_yaml(row0 + "  - [1, 0, -.inf, 0, 0, 0, 0]\n")),
              "inf.yaml:6: samples[1]: column 'y': must be finite, got '-.inf'"));
  EXPECT_TRUE(Contains(read_error_of("word.yaml", small_yaml(row0 + "  - [1, 0, 0, fast, 0, 0, 0]\n")),
              "word.yaml:6: samples[1]: column 'xd': expected a number, got 'fast'"));
  EXPECT_TRUE(Contains(read_error_of("quoted.yaml", small_yaml(row0 + "  - [1, 0, 0, 0, \"1\", 0, 0]\n")),
              "quoted.yaml:6: samples[1]: column 'yd': expected a number, got a quoted string '1'"));
  EXPECT_TRUE(Contains(read_error_of("nested.yaml", small_yaml(row0 + "  - [1, 0, 0, 0, 0, [2], 0]\n")),
              "nested.yaml:6: samples[1]: column 'xdd': expected a number, got a sequence"));
  EXPECT_TRUE(Contains(read_error_of("time.yaml", small_yaml(row0 + "  - [1, 0, 0, 0, 0, 0, 0]\n  - [1, 0, 0, 0, 0, 0, 0]\n")),
              "time.yaml:7: samples[2]: column 't': time 1 is not greater than the previous sample's 1"));
  EXPECT_TRUE(Contains(read_error_of("one.yaml", small_yaml(row0)), "one.yaml:5: has 1 sample, need at least 2"));
  EXPECT_TRUE(Contains(read_error_of("polynan.yaml",
                            small_yaml() + "polynomial:\n  ts: 0.5\n  T: 0.5\n  tf: 1\n  x: [0, .nan]\n  y: [0, 0]\n"),
              "polynan.yaml:11: polynomial.x[1]: must be finite, got '.nan'"));
  EXPECT_TRUE(Contains(read_error_of("syntax.yaml", "format: fivebar-trajectory\nsamples: [1, 2\n"),
              "syntax.yaml:3: YAML syntax error"));
}

// ---------------------------------------------------------------------------------------------
// Atomic writes

TEST_F(TrajectoryIo, AtomicWriteCreatesTheFileAndLeavesNoTemporary) {
  const std::string p = path("out.csv");
  write_ok(p, [&](std::ostream& os) { fivebar::io::write_csv(os, samples_); });
  EXPECT_EQ(read_text(p), csv_text());
  write_ok(p, [](std::ostream& os) { os << "replaced\n"; });
  EXPECT_EQ(read_text(p), "replaced\n");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "out.csv");
  }
  EXPECT_EQ(files, 1);
}

TEST_F(TrajectoryIo, AtomicWriteKeepsTheOldFileWhenTheWriterThrows) {
  const std::string p = path("keep.csv");
  write_text(p, "old contents\n");
  EXPECT_THROW(fivebar::io::write_file_atomic(p,
                                              [&](std::ostream& os) {
                                                fivebar::io::write_csv(os, samples_);
                                                throw std::runtime_error("writer failed");
                                              }),
               std::runtime_error);
  EXPECT_EQ(read_text(p), "old contents\n");
  EXPECT_FALSE(fs::exists(p + ".tmp." + std::to_string(::getpid())));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);

  // The exception is the writer's own, rethrown.
  try {
    fivebar::io::write_file_atomic(path("new.csv"), [](std::ostream&) { throw std::invalid_argument("mine"); });
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mine");
  }
  EXPECT_FALSE(fs::exists(path("new.csv")));
  EXPECT_FALSE(fs::exists(path("new.csv") + ".tmp." + std::to_string(::getpid())));
}

// What a SIGINT handler calls: the temporaries of staged and half-written files go, committed
// files stay; a staged file whose temporary was removed cannot be committed.
TEST_F(TrajectoryIo, RemoveTemporariesNowRemovesOnlyWhatIsInFlight) {
  const std::string tmp_suffix = ".tmp." + std::to_string(::getpid());
  write_ok(path("done.csv"), [](std::ostream& os) { os << "done\n"; });
  auto a = fivebar::io::stage_file(path("a.csv"), [](std::ostream& os) { os << "a\n"; });
  auto b = fivebar::io::stage_file(path("b.csv"), [](std::ostream& os) { os << "b\n"; });
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE(b.value.commit().ok());
  EXPECT_TRUE(fs::exists(path("a.csv") + tmp_suffix));
  // Half-written: the writer itself triggers the removal, as a signal during writing would.
  std::string seen;
  const auto c = fivebar::io::write_file_atomic(path("c.csv"), [&](std::ostream& os) {
    os << "c\n";
    seen = fs::exists(path("c.csv") + tmp_suffix) ? "there" : "missing";
    fivebar::io::remove_temporaries_now();
  });
  EXPECT_EQ(seen, "there");
  EXPECT_FALSE(c.ok());  // its temporary was removed under it
  EXPECT_FALSE(fs::exists(path("a.csv") + tmp_suffix));
  EXPECT_EQ(a.value.commit().error.kind, fivebar::io::WriteFailure::rename_failed);
  EXPECT_EQ(read_text(path("done.csv")), "done\n");
  EXPECT_EQ(read_text(path("b.csv")), "b\n");
  EXPECT_FALSE(fs::exists(path("a.csv")));
  EXPECT_FALSE(fs::exists(path("c.csv")));
}

TEST_F(TrajectoryIo, AtomicWriteToAMissingDirectoryThrows) {
  const std::string p = path("no/such/dir/out.csv");
  const fivebar::Result<void, WriteFailure> w = fivebar::io::write_file_atomic(p, [](std::ostream& os) { os << "x"; });
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error.kind, WriteFailure::cannot_create);
  EXPECT_TRUE(Contains(w.error.message, p + ": cannot create temporary file"));
  EXPECT_TRUE(Contains(w.error.message, "No such file or directory"));
  write_text(path("plain_file"), "not a directory\n");
  EXPECT_EQ(fivebar::io::write_file_atomic(path("plain_file/out.csv"), [](std::ostream& os) { os << "x"; }).error.kind,
            WriteFailure::cannot_create);
  EXPECT_EQ(read_text(path("plain_file")), "not a directory\n");
}

TEST_F(TrajectoryIo, AtomicWriteToAReadOnlyDirectoryThrows) {
  const fs::path ro = dir_ / "readonly";
  fs::create_directory(ro);
  write_text((ro / "old.csv").string(), "old\n");
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(ro.c_str(), W_OK) == 0) {  // root ignores permissions
    fs::permissions(ro, fs::perms::owner_all);
    GTEST_SKIP() << "directory permissions are not enforced for this user";
  }
  EXPECT_FALSE(fivebar::io::write_file_atomic((ro / "old.csv").string(), [](std::ostream& os) { os << "new\n"; }).ok());
  EXPECT_EQ(read_text((ro / "old.csv").string()), "old\n");
  fs::permissions(ro, fs::perms::owner_all);
}

TEST_F(TrajectoryIo, AtomicWriteOntoADirectoryThrowsAndCleansUp) {
  fs::create_directory(path("target.csv"));
  EXPECT_EQ(fivebar::io::write_file_atomic(path("target.csv"), [](std::ostream& os) { os << "x"; }).error.kind,
            WriteFailure::not_a_file);
  EXPECT_TRUE(fs::is_directory(path("target.csv")));
  EXPECT_FALSE(fs::exists(path("target.csv") + ".tmp." + std::to_string(::getpid())));
}

}  // namespace

// A refused value names its column or key as the failure's field too.
TEST_F(TrajectoryIo, RefusalsNameTheColumnOrKey) {
  write_text(path("nan.csv"), std::string(kRequired) + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0,nan\n");
  fivebar::Result<RecordedTrajectory, fivebar::io::IoFailure> r = fivebar::io::read_trajectory(path("nan.csv"));
  EXPECT_EQ(r.error.kind, fivebar::io::IoFailure::invalid);
  EXPECT_EQ(r.error.field, "ydd");
  write_text(path("cross.yaml"), small_yaml() + "crossing:\n  time: 0.5\n  start_assembly: 2\n  end_assembly: 1\n");
  r = fivebar::io::read_trajectory(path("cross.yaml"));
  EXPECT_EQ(r.error.field, "crossing.start_assembly");
  write_text(path("syntax.yaml"), "format: [\n");
  EXPECT_EQ(fivebar::io::read_trajectory(path("syntax.yaml")).error.kind, fivebar::io::IoFailure::syntax_error);
  EXPECT_EQ(fivebar::io::read_trajectory(path("none.csv")).error.kind, fivebar::io::IoFailure::cannot_open);
}

// Sample rows in the plain form are read as text, the rest by yaml-cpp: both readings agree bit for
// bit (a comment after `samples:` sends the same rows through yaml-cpp), and a lone ',' (which
// sends yaml-cpp's LoadAll into a loop) is a syntax error.
TEST_F(TrajectoryIo, PlainSampleRowsReadAsYamlCppReadsThem) {
  const std::string y = yaml_text();
  write_text(path("plain.yaml"), y);
  std::string slow = y;
  slow.replace(slow.find("\nsamples:\n"), 10, "\nsamples: # through yaml-cpp\n");
  write_text(path("slow.yaml"), slow);
  const RecordedTrajectory a = read_ok(path("plain.yaml")), b = read_ok(path("slow.yaml"));
  expect_bit_exact(a.samples, b.samples);
  expect_bit_exact(a.samples, samples_);
  // An error in a plain row has the line yaml-cpp would give.
  std::string bad = y;
  const size_t row3 = bad.find("\n  - [", bad.find("\n  - [", bad.find("\nsamples:\n") + 1) + 1);
  bad.insert(bad.find(", ", row3) + 2, "x");  // into t, after k
  int line = 1;
  for (size_t i = 0; i < row3 + 1; ++i) line += bad[i] == '\n';
  EXPECT_TRUE(Contains(read_error_of("bad.yaml", bad), "bad.yaml:" + std::to_string(line) + ": samples[1]: column 't': expected a number"))
      << read_error_of("bad.yaml", bad);
  EXPECT_TRUE(Contains(read_error_of("comma.yaml", ","), "comma.yaml:1: YAML syntax error: no YAML document can start with ','"));
  EXPECT_TRUE(Contains(read_error_of("two.yaml", small_yaml() + "---\nformat: x\n"), "two.yaml:8: expected one YAML document, found 2"));
}

// Found by fuzzing (tests/fuzz/regressions/trajectory): a last sample row without '\n' was an
// internal error. From text, with and without the final newline, plain rows and yaml-cpp agree.
TEST_F(TrajectoryIo, LastSampleRowWithoutNewlineLoads) {
  using fivebar::io::parse_trajectory;
  using fivebar::io::TrajectoryFormat;
  std::string y = yaml_text();
  ASSERT_EQ(y.back(), '\n');
  ASSERT_NE(y.rfind("  - ["), std::string::npos);
  ASSERT_EQ(y.find('\n', y.rfind("  - [")), y.size() - 1) << "samples are expected last";
  const std::string cut = y.substr(0, y.size() - 1);
  std::string slow = cut;
  slow.replace(slow.find("\nsamples:\n"), 10, "\nsamples: # through yaml-cpp\n");
  for (const std::string& text : std::vector<std::string>{y, cut, slow}) {
    const auto r = parse_trajectory(text, TrajectoryFormat::yaml, "t.yaml");
    ASSERT_TRUE(r.ok()) << r.error.message;
    expect_bit_exact(r.value.samples, samples_);
  }
}

// g17_to (the writers' formatter, io/text.cpp) gives exactly std::to_chars' %.17g characters:
// random bit patterns over the magnitudes written (its exact 128-bit path) and beyond (fallback),
// ties, powers of ten and their neighbours, values that round up to the next power of ten.
TEST(Numbers, G17MatchesToCharsExactly) {
  auto expect_same = [](double x) {
    char a[64], b[64];
    const auto r = std::to_chars(a, a + sizeof a, x, std::chars_format::general, 17);
    const std::string want(a, r.ptr), got(b, fivebar::io::g17_to(b, x));
    ASSERT_EQ(got, want) << "bits " << std::hex << [&] { std::uint64_t u; std::memcpy(&u, &x, 8); return u; }();
  };
  std::uint64_t state = 12345;
  auto next = [&] { return state = state * 6364136223846793005ULL + 1442695040888963407ULL; };
  for (int i = 0; i < 2000000; ++i) {
    const std::uint64_t u = next();
    // Exponents around 1e-8 .. 1e17, every mantissa pattern, both signs.
    const std::uint64_t exp = 1023 - 27 + (u >> 40) % 84;
    const std::uint64_t bits = (u & 0x800FFFFFFFFFFFFFULL) | (exp << 52);
    double x;
    std::memcpy(&x, &bits, 8);
    expect_same(x);
  }
  for (int p = -12; p <= 20; ++p) {
    const double t = std::pow(10.0, p);
    for (double x : {t, std::nextafter(t, 0.0), std::nextafter(t, 1e300), 0.5 * t, 9.99999999999999995 * t})
      expect_same(x), expect_same(-x);
  }
  // Exact ties at the 17th digit (18 significant digits ending in 5, exactly representable).
  for (double x : {1234567890123456.25, 1234567890123456.75, 2345678901234567.5 / 2, 123456789012345.125,
                   123456789012345.375, 12345678901234.0625})
    expect_same(x), expect_same(-x);
  for (double x : {0.0, -0.0, 1e-6, 0.1, 0.2, 0.3, 1.0 / 3, 2.5, 0.125, 4503599627370495.5, 4503599627370496.0,
                   9007199254740993.0, 1e300, 5e-324, std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    expect_same(x), expect_same(-x);
}

// README "Robust crossings": a robust design's cond(A) threshold travels with the trajectory, in
// the YAML and in the CSV's sidecar, and only values the robot file would take are read back.
TEST_F(TrajectoryIo, TheControllersThresholdIsRecordedAndChecked) {
  TrajectoryYamlMeta m = meta();
  m.cond_threshold = 12.765180070092419;
  m.robot_sha256 = std::string(64, 'a');
  std::ostringstream y;
  fivebar::report::write_plan_yaml(y, m, plan_, samples_);
  const auto back = fivebar::io::parse_trajectory(y.str(), fivebar::io::TrajectoryFormat::yaml, "r.yaml");
  ASSERT_TRUE(back.ok()) << back.error.message;
  ASSERT_TRUE(back.value.cond_threshold.has_value());
  EXPECT_EQ(*back.value.cond_threshold, 12.765180070092419);  // bit-exact
  EXPECT_FALSE(fivebar::io::parse_trajectory(yaml_text(), fivebar::io::TrajectoryFormat::yaml, "p.yaml").value.cond_threshold);
  const std::string text = y.str();
  const size_t at = text.find("  cond_threshold: 12.765");
  ASSERT_NE(at, std::string::npos);
  const size_t eol = text.find('\n', at);
  for (const char* bad : {"0.5", ".nan", "x", "2e6"}) {
    const std::string t = text.substr(0, at) + "  cond_threshold: " + bad + text.substr(eol);
    const auto r = fivebar::io::parse_trajectory(t, fivebar::io::TrajectoryFormat::yaml, "r.yaml");
    EXPECT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error.message.find("controller.cond_threshold"), std::string::npos) << r.error.message;
  }
  const std::string other = text.substr(0, at) + "  gain: 1" + text.substr(eol);
  EXPECT_FALSE(fivebar::io::parse_trajectory(other, fivebar::io::TrajectoryFormat::yaml, "r.yaml").ok());
  // The sidecar.
  std::ostringstream sc;
  fivebar::io::write_csv_sidecar(sc, fivebar::io::CsvSidecar{m, "r.csv", fivebar::io::CsvColumns::all(),
                                                             static_cast<long>(samples_.size()), true},
                                 plan_.trajectory);
  RecordedTrajectory into;
  const auto parsed = fivebar::io::parse_csv_sidecar(sc.str(), "r.meta.yaml", into);
  ASSERT_TRUE(parsed.ok()) << parsed.error.message;
  ASSERT_TRUE(into.cond_threshold.has_value());
  EXPECT_EQ(*into.cond_threshold, 12.765180070092419);
  std::string s = sc.str();
  const size_t c0 = s.find("cond_threshold: 12.765");
  s.replace(c0, s.find('\n', c0) - c0, "cond_threshold: 0");
  RecordedTrajectory bad;
  const auto r = fivebar::io::parse_csv_sidecar(s, "r.meta.yaml", bad);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.message.find("controller.cond_threshold"), std::string::npos) << r.error.message;
}
