// Problem files: what they hold, and every error naming the file, the line and the problem. The
// format (keys, types, ids) is io's; the ranges are the planner's and the optimiser's validate(),
// applied by the batch layer's loader.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <sstream>

#include <fivebar/io/problem_file.hpp>
#include <fivebar/pipeline/problems.hpp>

#include <filesystem>

#include "fifo_fixture.hpp"

using namespace fivebar;
using namespace fivebar::pipeline;

namespace {
const std::string kDir = FIVEBAR_TEST_DATA_DIR "/problems/";

std::vector<BatchProblem> load(const std::string& path) {
  const Result<std::vector<BatchProblem>, io::IoFailure> r = load_problems(path);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.value;
}
std::string error_of(const std::string& path) {
  const Result<std::vector<BatchProblem>, io::IoFailure> r = load_problems(path);
  return r.ok() ? "(no error)" : r.error.message;
}
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(ProblemFile, YamlDefaultsAndOverrides) {
  const std::vector<BatchProblem> p = load(kDir + "good.yaml");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].id, "example");
  EXPECT_EQ(p[0].request.start, Vec2(0.1, 0.3));
  EXPECT_EQ(p[0].request.duration, 1.0);  // the problem's own value
  EXPECT_EQ(p[0].request.t_cross, 0.5);
  EXPECT_EQ(p[0].rate, 500.0);            // from defaults
  EXPECT_EQ(p[0].line, 8);
  EXPECT_EQ(p[1].request.duration, 1.2);
  EXPECT_EQ(p[1].request.t_cross, 0.6);
  EXPECT_TRUE(p[1].singular_auto);
  EXPECT_EQ(p[1].request.criterion, Criterion::reciprocal);
  EXPECT_EQ(p[1].request.vanish, 1);
  EXPECT_EQ(p[1].request.degree, 9);
  EXPECT_TRUE(p[1].plan_options.snap);
}

// README "Limits": the limit keys over the robot's limits, from defaults and per problem.
TEST(ProblemFile, LimitKeysOverTheRobotsLimits) {
  const std::vector<BatchProblem> p = load(kDir + "limits.yaml");
  ASSERT_EQ(p.size(), 2u);
  Robot robot;
  robot.limits.joint_velocity = {9.0, 8.0};
  const Limits a = p[0].robot_for(robot).limits, b = p[1].robot_for(robot).limits;
  EXPECT_EQ(a.joint_velocity[0], 2.5);
  EXPECT_EQ(a.joint_velocity[1], 2.5);
  EXPECT_EQ(a.joint_acceleration[1], 100.0);  // from defaults
  EXPECT_EQ(a.task_speed, Limits::kNone);
  EXPECT_EQ(b.joint_velocity[1], 8.0);        // the robot's own
  EXPECT_EQ(b.task_speed, 0.5);
  const std::vector<BatchProblem> bad =
      load(write_temp("badlimit.yaml", "problems:\n  - {id: x, start: [0.1, 0.3], end: [0, 0.1], task_speed_limit: 0}\n"));
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].refusal.kind, Failure::bad_input);
  EXPECT_EQ(bad[0].refusal.message, "task_speed_limit: 0 must be > 0 (a limit is a positive finite number)");
}

TEST(ProblemFile, RecordsKeepWhereEachValueWasWritten) {
  const Result<std::vector<io::ProblemRecord>, io::IoFailure> r = io::read_problem_file(kDir + "good.yaml");
  ASSERT_TRUE(r.ok()) << r.error.message;
  const io::ProblemValue* rate = r.value[0].option("rate");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(r.value[0].where("rate"), "defaults.rate");
  EXPECT_EQ(rate->line, 6);
  const io::ProblemValue* tc = r.value[0].option("t_cross");
  ASSERT_NE(tc, nullptr);
  EXPECT_EQ(r.value[0].where("t_cross"), "problem 'example'.t_cross");
  EXPECT_EQ(tc->text, "");  // a number keeps its value, not its text
  EXPECT_EQ(r.value[1].option("criterion")->text, "reciprocal");
  EXPECT_EQ(r.value[1].option("criterion")->type, io::ProblemValueType::name);
}

TEST(ProblemFile, CsvWithEmptyFieldsForDefaults) {
  const std::vector<BatchProblem> p = load(kDir + "good.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].request.t_cross, PlanRequest{}.t_cross);
  EXPECT_FALSE(p[0].plan_options.snap);
  EXPECT_EQ(p[1].request.t_cross, 0.45);
  EXPECT_TRUE(p[1].plan_options.snap);
  EXPECT_EQ(p[1].line, 3);
}

TEST(ProblemFile, WrittenFilesReadBackExactly) {
  std::vector<BatchProblem> p = load(kDir + "good.yaml");
  p[1].singular_auto = false;
  p[1].request.singular = Vec2(0.1 / 3, 2.0 / 7);
  p[1].request.criterion = Criterion::wp_zero;
  p[1].request.degree = 0;
  for (const char* ext : {".yaml", ".csv"}) {
    const std::string path = ::testing::TempDir() + "/roundtrip" + ext;
    {
      std::ofstream os(path);
      if (std::string(ext) == ".csv") ASSERT_TRUE(io::write_problems_csv(os, records_of(p)).ok());
      else io::write_problems_yaml(os, records_of(p), "comment");
    }
    const std::vector<BatchProblem> q = load(path);
    ASSERT_EQ(q.size(), p.size());
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(q[i].id, p[i].id);
      EXPECT_EQ(q[i].request.start, p[i].request.start);
      EXPECT_EQ(q[i].request.singular, p[i].request.singular);
      EXPECT_EQ(q[i].request.end, p[i].request.end);
      EXPECT_EQ(q[i].request.t_cross, p[i].request.t_cross);
      EXPECT_EQ(q[i].request.duration, p[i].request.duration);
    }
  }
}

TEST(ProblemFile, ErrorsNameFileLineProblemAndReason) {
  struct Case {
    std::string path;
    const char* want;
  } cases[] = {
      {kDir + "duplicate_id.yaml", "duplicate_id.yaml:6: problem 'a': duplicate id, ignoring case (first defined on line 2)"},
      {kDir + "unknown_key.yaml", "unknown_key.yaml:6: problems[0].speed: unknown key 'speed'"},
      {kDir + "bad_value.yaml", "bad_value.yaml:5: problem 'a'.end[1]: must be finite, got '.nan'"},
      // Types are io's, and a wrong type stops the file at its line.
      {write_temp("int.yaml", "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], vanish: 1.5}\n"),
       "int.yaml:2: problem 'a'.vanish: expected a whole number, got '1.5'"},
      {kDir + "bad_id.yaml", "bad_id.yaml:2: problem '../escape': id must be letters, digits"},
      {kDir + "duplicate_id.csv", "duplicate_id.csv:3: problem 'a': duplicate id, ignoring case (first defined on line 2)"},
      {kDir + "bad_number.csv", "bad_number.csv:2: problem 'a': end_x: expected a finite number, got 'zero'"},
      {kDir + "unknown_column.csv", "unknown_column.csv:1: unknown column 'speed'"},
      {kDir + "missing.yaml", "missing.yaml: cannot open file"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.path);
    EXPECT_NE(e.find(c.want), std::string::npos) << c.path << ": " << e;
  }
}

// A value that the planner, the optimiser or the job refuses refuses its problem alone: the batch
// writes its bad_input row and runs the others (README "Problem files").
TEST(ProblemFile, RefusedValuesRefuseTheirProblemOnly) {
  struct Case {
    std::string text;  // the problem's own options
    const char* key;
    const char* message;
  } cases[] = {
      {"t_cross: 1.5", "t_cross", "t_cross: 1.5 s must lie strictly between 0 and the duration 1 s"},
      {"degree: 5", "degree", "degree: 5 must be in 10..15 (at least the 10 conditions per axis)"},
      {"criterion: w", "criterion", "criterion: expected wp-zero or reciprocal, got 'w'"},
      {"optimize: torque, torque_limit: -3", "torque_limit", "torque_limit: -3 N·m must be a positive finite torque"},
      {"rate: 0", "rate", "rate: 0 Hz must be in (0, 1 MHz]"},
      {"rate: 1e9", "rate", "rate: 1e+09 Hz must be in (0, 1 MHz]"},
      {"duration: 4000", "duration", "duration: 4000 s must be a time in (0, 3600] s"},
      {"locus_tolerance: 0", "locus_tolerance", "locus_tolerance: 0 m must be > 0"},
      {"optimize: torque, max_iter: 0", "max_iter", "max_iter: 0 must be in 1..100000"},
      // Options that do not apply, as on the command line.
      {"torque_limit: 5", "torque_limit", "torque_limit: does not apply without optimize"},
      {"solver: nlopt", "solver", "solver: does not apply without optimize"},
      {"free_ts: true", "free_ts", "free_ts: does not apply without optimize"},
      {"degree: 0", "degree", "degree: 0 is not a degree; leave degree out for the default"},
  };
  std::string yaml = "problems:\n  - {id: good, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1]}\n";
  for (size_t i = 0; i < std::size(cases); ++i)
    yaml += "  - {id: p" + std::to_string(i) + ", start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1], " +
            cases[i].text + "}\n";
  const std::vector<BatchProblem> p = load(write_temp("refused.yaml", yaml));
  ASSERT_EQ(p.size(), std::size(cases) + 1);
  EXPECT_TRUE(p[0].refusal.ok());
  for (size_t i = 0; i < std::size(cases); ++i) {
    const Error<Failure>& e = p[i + 1].refusal;
    EXPECT_EQ(e.kind, Failure::bad_input) << cases[i].text;
    EXPECT_EQ(e.field, cases[i].key);
    EXPECT_EQ(e.message, cases[i].message);
  }
  // A file-wide default is named as such, on every problem that takes it.
  const std::vector<BatchProblem> d = load(kDir + "bad_default.yaml");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].refusal.message, "defaults.vanish: 9 must be 0..6");
}

// Problem files may come through a pipe (`--batch <(...)` named .csv or .yaml here); a YAML one is
// refused past its 16 MiB cap, after 16 MiB + 1 bytes; a directory is not a problem file.
TEST(ProblemFile, PipesAreReadUpToTheCap) {
  const std::string yaml = "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n";
  const std::string csv = "id,start_x,start_y,singular_x,singular_y,end_x,end_y\na,0.1,0.3,0.05,0.2,0,0.1\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"fifo.yaml", yaml}, {"fifo.csv", csv}}) {
    const std::string p = ::testing::TempDir() + "/" + name;
    const auto r = test::through_fifo(p, text, [&] { return io::read_problem_file(p); });
    ASSERT_TRUE(r.ok()) << r.error.message;
    ASSERT_EQ(r.value.size(), 1u);
    EXPECT_EQ(r.value[0].id, "a");
  }
  std::string big = yaml;
  big.reserve(io::kMaxYamlProblemFileBytes + 100);
  while (big.size() <= io::kMaxYamlProblemFileBytes) big += "# padding padding padding padding padding padding\n";
  const std::string p = ::testing::TempDir() + "/big_fifo.yaml";
  const auto r = test::through_fifo(p, big, [&] { return io::read_problem_file(p); });
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.message, p + ": holds more than the 16.0 MiB a YAML problem file may be (about 100 000 problems; "
                                 "a CSV problem file may be 1.0 GiB) (not a regular file: read up to the limit)");
  const std::string dir = ::testing::TempDir() + "/dir.csv";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of(dir), dir + ": is a directory, not a CSV problem file");
}

TEST(ProblemFile, BytesThatAreNotTextAreRefused) {
  const std::string csv = write_temp("nul.csv", "id,start_x,start_y,singular_x,singular_y,end_x,end_y\na,0.1,0" + std::string(1, '\0') +
                                                 ".3,0.05,0.2,0,0.1\n");
  EXPECT_EQ(error_of(csv), csv + ":2: NUL byte (column 8); not a text file");
  const std::string yaml = write_temp("esc.yaml", "problems:\n  - {id: \"a\x1b[31m\", start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n");
  EXPECT_EQ(error_of(yaml), yaml + ":2: control character \\x1b (column 12); not a text file");
  EXPECT_EQ(io::parse_problem_file("id\f", true, "t.csv").error.message,
            "t.csv:1: control character \\x0c (column 3); not a text file");
}

TEST(ProblemFile, MessagesAreOnePrintableLine) {
  const std::string p = write_temp("ctl.yaml", "problems:\n  - {id: \"a\\nb\\e\", start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], "
                                               "criterion: \"w\\t\"}\n");
  EXPECT_EQ(error_of(p), p + ":2: problem 'a\\nb\\x1b': " "id must be letters, digits, '_', '-' or '.', not start with '.' or "
                              "'summary' (it names the output file)");
  const std::string v = write_temp("ctl2.yaml", "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], "
                                                "vanish: \"1\\n2\"}\n");
  EXPECT_EQ(error_of(v), v + ":2: problem 'a'.vanish: expected a whole number, got a quoted string '1\\n2' (a quoted value is "
                         "not a number)");
}

// One rule with robot files (issue 33): a quoted value is not a number, at every key that takes a
// number, a whole number or a boolean, in a problem and in the defaults; names may be quoted.
TEST(ProblemFile, AQuotedValueIsNotANumber) {
  for (const fivebar::io::ProblemKey& k : fivebar::io::kProblemKeys) {
    if (k.type == fivebar::io::ProblemValueType::name) continue;
    const std::string value = k.type == fivebar::io::ProblemValueType::boolean ? "true" : "2";
    const std::string want = k.type == fivebar::io::ProblemValueType::boolean ? "true or false"
                             : k.type == fivebar::io::ProblemValueType::integer ? "a whole number" : "a number";
    for (const char* quote : {"'", "\""}) {
      const std::string q = quote + value + quote;
      const std::string p = write_temp("quoted.yaml", "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], " +
                                                          std::string(k.key) + ": " + q + "}\n");
      EXPECT_NE(error_of(p).find(":2: problem 'a'." + std::string(k.key) + ": expected " + want + ", got a quoted string '" +
                                 value + "' (a quoted value is not a "),
                std::string::npos) << error_of(p);
      const std::string d = write_temp("quoted_defaults.yaml", "defaults:\n  " + std::string(k.key) + ": " + q +
                                                                   "\nproblems:\n  - id: a\n    start: [0.1, 0.3]\n"
                                                                   "    singular: [0.05, 0.2]\n    end: [0, 0.1]\n");
      EXPECT_NE(error_of(d).find(":2: defaults." + std::string(k.key) + ": expected " + want + ", got a quoted string"),
                std::string::npos) << error_of(d);
    }
  }
  const std::string named = write_temp("quoted_name.yaml", "problems:\n  - {id: 'a', start: [0.1, 0.3], singular: [0.05, 0.2], "
                                                           "end: [0, 0.1], criterion: 'reciprocal'}\n");
  EXPECT_EQ(error_of(named), "(no error)");
}

TEST(ProblemFile, DuplicateKeysAreRefusedAtEveryLevel) {
  const std::string rec = "  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1]}\n";
  const std::string p1 = write_temp("dup1.yaml", "problems:\n" + rec + "problems:\n" + rec);
  EXPECT_EQ(error_of(p1), p1 + ":3: problems: duplicate key 'problems' (first on line 1)");
  const std::string p2 = write_temp("dup2.yaml", "defaults:\n  rate: 100\n  degree: 9\n  rate: 200\nproblems:\n" + rec);
  EXPECT_EQ(error_of(p2), p2 + ":4: defaults.rate: duplicate key 'rate' (first on line 2)");
  const std::string p3 = write_temp("dup3.yaml", "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], end: [0, 0.2]}\n");
  EXPECT_EQ(error_of(p3), p3 + ":2: problems[0].end: duplicate key 'end' (first on line 2)");
}

// Integer options are whole numbers as written, in YAML and CSV alike (as on the command line).
TEST(ProblemFile, IntegerOptionsAreWrittenWhole) {
  const std::string rec = "  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], ";
  struct Case {
    const char* option;
    const char* want;
  } cases[] = {
      {"degree: 9.0", "problem 'a'.degree: expected a whole number, got '9.0'"},
      {"vanish: 2e0", "problem 'a'.vanish: expected a whole number, got '2e0'"},
      {"max_iter: 1E2", "problem 'a'.max_iter: expected a whole number, got '1E2'"},
      {"vanish: 2.5", "problem 'a'.vanish: expected a whole number, got '2.5'"},
      {"max_iter: 99999999999", "problem 'a'.max_iter: expected a whole number of magnitude at most 1e9, got '99999999999'"},
  };
  for (const Case& c : cases) {
    const std::string p = write_temp("whole.yaml", "problems:\n" + rec + c.option + "}\n");
    EXPECT_EQ(error_of(p), p + ":2: " + c.want);
  }
  const std::string d = write_temp("whole_default.yaml", "defaults:\n  degree: 9.\nproblems:\n" + rec + "rate: 100}\n");
  EXPECT_EQ(error_of(d), d + ":2: defaults.degree: expected a whole number, got '9.'");
  const std::string csv = write_temp("whole.csv", "id,start_x,start_y,singular_x,singular_y,end_x,end_y,degree\n"
                                                  "a,0.1,0.3,0.05,0.2,0,0.1,9\nb,0.1,0.3,0.05,0.2,0,0.1,9.0\n");
  EXPECT_EQ(error_of(csv), csv + ":3: problem 'b': degree: expected a whole number, got '9.0'");
  EXPECT_TRUE(io::parse_problem_file("problems:\n" + rec + "degree: 9, vanish: -0, max_iter: +50}\n", false).ok());
}

TEST(ProblemFile, NumbersOutOfRangeForADoubleAreNamed) {
  const std::string r = "out of range for a double (magnitudes 4.9e-324 to 1.8e308, or 0), got ";
  const std::string y = write_temp("range.yaml", "problems:\n  - {id: a, start: [0.1, 1e-400], singular: [0.05, 0.2], end: [0, 0.1]}\n");
  EXPECT_EQ(error_of(y), y + ":2: problem 'a'.start[1]: " + r + "'1e-400'");
  const std::string o = write_temp("range2.yaml", "problems:\n  - {id: a, start: [0.1, 0.3], singular: [0.05, 0.2], end: [0, 0.1], rate: 1e400}\n");
  EXPECT_EQ(error_of(o), o + ":2: problem 'a'.rate: " + r + "'1e400'");
  const std::string c = write_temp("range.csv", "id,start_x,start_y,singular_x,singular_y,end_x,end_y,degree\n"
                                                "a,0.1,0.3,0.05,0.2,1e-400,0.1,\nb,0.1,0.3,0.05,0.2,0,0.1,1e999\n");
  EXPECT_EQ(error_of(c), c + ":2: problem 'a': end_x: " + r + "'1e-400'");
  const std::string c2 = write_temp("range2.csv", "id,start_x,start_y,singular_x,singular_y,end_x,end_y,degree\n"
                                                  "b,0.1,0.3,0.05,0.2,0,0.1,1e999\n");
  EXPECT_EQ(error_of(c2), c2 + ":2: problem 'b': degree: " + r + "'1e999'");
}

// Chains of crossings (README "Problem files", docs/chains.md): `singular` as a list of points in
// path order, n - 1 `via`, optional `via_time` and `t_cross` lists (s from the start).
namespace {
const std::string kCycle = "singular: [[0.0553109645, 0.2], [0, -0.028738366462]], via: [[0, 0.1]]";  // docs/chains.md
const std::string kChainFile =
    "defaults:\n"
    "  t_cross: 0.4\n"  // one time: does not apply to a chain (its crossings default to each segment's middle)
    "  rate: 500\n"
    "problems:\n"
    "  - {id: cycle, start: [0.1, 0.3], " + kCycle + ", end: [0, -0.1]}\n"
    "  - {id: timed, start: [0.1, 0.3], " + kCycle + ", via_time: [1.2], t_cross: [0.6, 1.9], duration: 2.5, end: [0, -0.1]}\n"
    "  - {id: one, start: [0.1, 0.3], singular: [[0.0553109645, 0.2]], end: [0, 0.1]}\n"
    "  - {id: single, start: [0.1, 0.3], singular: [0.0553109645, 0.2], end: [0, 0.1]}\n";
}  // namespace

TEST(ProblemFile, ChainsParse) {
  const std::vector<BatchProblem> p = load(write_temp("chains.yaml", kChainFile));
  ASSERT_EQ(p.size(), 4u);
  for (const BatchProblem& q : p) EXPECT_TRUE(q.refusal.ok()) << q.id << ": " << q.refusal.message;
  const ChainRequest& c = p[0].chain_request;
  EXPECT_TRUE(p[0].chain);
  ASSERT_EQ(c.singular.size(), 2u);
  EXPECT_EQ(c.singular[1], Vec2(0, -0.028738366462));
  ASSERT_EQ(c.via.size(), 1u);
  EXPECT_EQ(c.via[0], Vec2(0, 0.1));
  EXPECT_TRUE(c.via_time.empty());
  EXPECT_TRUE(c.t_cross.empty());   // the default's 0.4 does not apply
  EXPECT_EQ(c.duration, 2.0);       // no duration: 1 s per crossing, as on the command line
  EXPECT_EQ(p[0].rate, 500.0);      // other defaults do
  // The summary's fields: the first crossing point, at the middle of the first 1 s segment.
  EXPECT_EQ(p[0].request.singular, Vec2(0.0553109645, 0.2));
  EXPECT_EQ(p[0].request.t_cross, 0.5);
  EXPECT_EQ(p[0].request.duration, 2.0);
  const ChainRequest& t = p[1].chain_request;
  EXPECT_EQ(t.via_time, std::vector<double>{1.2});
  EXPECT_EQ(t.t_cross, (std::vector<double>{0.6, 1.9}));
  EXPECT_EQ(t.duration, 2.5);
  EXPECT_EQ(p[1].request.t_cross, 0.6);
  EXPECT_TRUE(p[2].chain);  // a list of one point is a chain of one crossing
  EXPECT_EQ(p[2].chain_request.singular.size(), 1u);
  EXPECT_TRUE(p[2].chain_request.via.empty());
  EXPECT_EQ(p[2].chain_request.duration, 1.0);
  EXPECT_FALSE(p[3].chain);
  EXPECT_EQ(p[3].request.t_cross, 0.4);  // the default applies to a single crossing
  const Result<std::vector<io::ProblemRecord>, io::IoFailure> r = io::parse_problem_file(kChainFile, false);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value[0].option("t_cross"), nullptr);
}

// Wrong types, counts and non-finite numbers stop the file, naming the line, problem and key.
TEST(ProblemFile, ChainErrorsNameFileLineProblemAndKey) {
  const std::string two = "singular: [[0.0553109645, 0.2], [0, -0.028738366462]]";
  struct Case {
    std::string extra;
    const char* want;
  } cases[] = {
      {two, "problem 'c'.via: 2 crossing point(s) need exactly 1 via(s), one between each two crossings; got 0"},
      {two + ", via: [[0, 0.1], [0, 0.05]]", "problem 'c'.via: 2 crossing point(s) need exactly 1 via(s), one between each two crossings; got 2"},
      {two + ", via: [0, 0.1]", "problem 'c'.via[0]: expected [x, y] in metres, got '0'"},
      {two + ", via: [[0, .nan]]", "problem 'c'.via[0][1]: must be finite, got '.nan'"},
      {two + ", via: [[0, 0.1]], via_time: 1", "problem 'c'.via_time: a chain takes a list of times [t1, ...] (s from the start), got '1'"},
      {two + ", via: [[0, 0.1]], via_time: [1, 2]", "problem 'c'.via_time: 2 crossing point(s) need exactly 1 via time(s), one per via; got 2"},
      {two + ", via: [[0, 0.1]], via_time: [.inf]", "problem 'c'.via_time[0]: must be finite, got '.inf'"},
      {two + ", via: [[0, 0.1]], t_cross: 0.5", "problem 'c'.t_cross: a chain takes a list of times [t1, ...] (s from the start), got '0.5'"},
      {two + ", via: [[0, 0.1]], t_cross: [0.5]", "problem 'c'.t_cross: 2 crossing point(s) need exactly 2 crossing time(s), one per crossing; got 1"},
      {two + ", via: [[0, 0.1]], t_cross: [0.5, x]", "problem 'c'.t_cross[1]: expected a number, got 'x'"},
      {"singular: [0.0553109645, 0.2], via: [[0, 0.1]]", "problem 'c'.via: needs singular as a list of crossing points [[x1, y1], [x2, y2], ...] (a chain of crossings, docs/chains.md)"},
      {"singular: [0.0553109645, 0.2], t_cross: [0.5]", "problem 'c'.t_cross: a list of crossing times needs singular as a list of crossing points (a chain); one crossing takes one time (s)"},
      {"singular: [[0.0553109645, 0.2], 3]", "problem 'c'.singular[1]: expected [x, y] in metres, got '3'"},
  };
  for (const Case& c : cases) {
    const std::string p = write_temp("chain_err.yaml", "problems:\n  - {id: c, start: [0.1, 0.3], end: [0, -0.1], " + c.extra + "}\n");
    EXPECT_EQ(error_of(p), p + ":2: " + c.want) << c.extra;
  }
  // A `via` key in defaults is unknown there (a chain's lists are the problem's own).
  const std::string d = write_temp("chain_def.yaml", "defaults:\n  via: [[0, 0.1]]\nproblems:\n  - {id: c, start: [0.1, 0.3], end: [0, 0.1]}\n");
  EXPECT_NE(error_of(d).find(d + ":2: defaults.via: unknown key 'via'"), std::string::npos) << error_of(d);
  // CSV has no columns for lists: a `via` column says so (README "Problem files").
  const std::string csv = write_temp("chain.csv", "id,start_x,start_y,singular_x,singular_y,end_x,end_y,via\n");
  EXPECT_EQ(error_of(csv), csv + ":1: column 'via': a chain of crossings (several crossing points with vias) is written in a "
                                 "YAML problem file only");
}

// A value plan_chain's validate() refuses refuses its problem alone: bad_input, the key and index.
TEST(ProblemFile, ChainValuesRefuseTheirProblemOnly) {
  struct Case {
    std::string extra;
    const char* key;
    const char* message;
  } cases[] = {
      {"via_time: [2.5]", "via_time",
       "via_time[0]: via 1 at 2.5 s: the via times must increase strictly from 0 (start) and stay below the duration 2 s"},
      {"t_cross: [0.5, 0.9]", "t_cross",
       "t_cross[1]: the 2nd crossing time 0.9 s lies outside its segment: crossing 2 must come strictly between 1 s (via 1) and 2 s (end)"},
      {"duration: 4000", "duration", "duration: 4000 s must be a time in (0, 3600] s"},
      {"vanish: 9", "vanish", "vanish: 9 must be 0..6"},
      {"optimize: torque", "optimize", "optimize: does not apply to a chain of crossings: optimising a chain is not in scope (docs/chains.md)"},
  };
  std::string yaml = "problems:\n  - {id: good, start: [0.1, 0.3], " + kCycle + ", end: [0, -0.1]}\n";
  for (size_t i = 0; i < std::size(cases); ++i)
    yaml += "  - {id: p" + std::to_string(i) + ", start: [0.1, 0.3], " + kCycle + ", end: [0, -0.1], " + cases[i].extra + "}\n";
  const std::vector<BatchProblem> p = load(write_temp("chain_refused.yaml", yaml));
  ASSERT_EQ(p.size(), std::size(cases) + 1);
  EXPECT_TRUE(p[0].refusal.ok()) << p[0].refusal.message;
  for (size_t i = 0; i < std::size(cases); ++i) {
    const Error<Failure>& e = p[i + 1].refusal;
    EXPECT_EQ(e.kind, Failure::bad_input) << cases[i].extra;
    EXPECT_EQ(e.field, cases[i].key) << cases[i].extra;
    EXPECT_EQ(e.message, cases[i].message) << cases[i].extra;
  }
}

// write_problems_yaml writes chains back so that they read back exactly (17 significant digits);
// the CSV writer refuses them, writing nothing.
TEST(ProblemFile, ChainsReadBackExactly) {
  std::vector<BatchProblem> p = load(write_temp("chains_rt.yaml", kChainFile));
  p[1].chain_request.via[0] = Vec2(0.1 / 3, 2.0 / 7);  // numbers that need all 17 digits
  p[1].chain_request.via_time[0] = 1.0 / 3 + 1;
  p[1].chain_request.t_cross = {0.1 / 0.3, 1.7 + 1e-13};
  const std::string path = ::testing::TempDir() + "/chains_rt2.yaml";
  {
    std::ofstream os(path);
    io::write_problems_yaml(os, records_of(p), "chains");
  }
  const std::vector<BatchProblem> q = load(path);
  ASSERT_EQ(q.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q[i].id, p[i].id);
    EXPECT_EQ(q[i].chain, p[i].chain);
    const ChainRequest &a = q[i].chain_request, &b = p[i].chain_request;
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.end, b.end);
    EXPECT_EQ(a.singular, b.singular);
    EXPECT_EQ(a.via, b.via);
    EXPECT_EQ(a.via_time, b.via_time);
    EXPECT_EQ(a.t_cross, b.t_cross);
    EXPECT_EQ(a.duration, b.duration);
    EXPECT_EQ(q[i].request.singular, p[i].request.singular);
    EXPECT_EQ(q[i].request.duration, p[i].request.duration);
    if (!p[i].chain) {
      EXPECT_EQ(q[i].request.t_cross, p[i].request.t_cross);
    }
  }
  std::ostringstream csv;
  const Result<void, io::IoFailure> w = io::write_problems_csv(csv, records_of(p));
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error.message, "problem 'cycle': a chain of crossings (2 crossing points, vias) cannot be written as CSV; write a "
                             "YAML problem file");
  EXPECT_EQ(csv.str(), "");
}

// The plain-form reader (README "Problem files", issue 15) against yaml-cpp alone: on every text
// it accepts, the records are the yaml-cpp reader's, field for field and line for line; on every
// other text parse_problem_file() gives the yaml-cpp reader's records or its error, word for word.
// Texts: the test data, the bundled example, written files with every option type, hand-written
// layouts, and random one-edit mutations of each (a brute-force search for a disagreement).
namespace {
bool same_value(const io::ProblemValue& a, const io::ProblemValue& b) {
  return a.type == b.type && std::memcmp(&a.number, &b.number, sizeof(double)) == 0 && a.text == b.text &&
         a.line == b.line && a.from_defaults == b.from_defaults;
}
std::string differ(const std::vector<io::ProblemRecord>& a, const std::vector<io::ProblemRecord>& b) {
  if (a.size() != b.size()) return "counts " + std::to_string(a.size()) + " / " + std::to_string(b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const io::ProblemRecord &p = a[i], &q = b[i];
    const bool ok = p.id == q.id && p.line == q.line && p.start == q.start && p.end == q.end && p.singular == q.singular &&
                    p.singular_auto == q.singular_auto && p.singular_segment == q.singular_segment && p.chain == q.chain &&
                    p.chain_singular == q.chain_singular && p.via == q.via && p.via_time == q.via_time &&
                    p.chain_t_cross == q.chain_t_cross && p.options.size() == q.options.size() &&
                    std::equal(p.options.begin(), p.options.end(), q.options.begin(), [](const auto& x, const auto& y) {
                      return x.first == y.first && same_value(x.second, y.second);
                    });
    if (!ok) return "record " + std::to_string(i) + " (" + p.id + " / " + q.id + ")";
  }
  return "";
}
struct Decisions {
  long plain = 0, total = 0;
};
void expect_same_decision(const std::string& text, Decisions& d) {
  ++d.total;
  const Result<std::vector<io::ProblemRecord>, io::IoFailure> ref = io::detail::parse_problem_yaml_reference(text, "t.yaml");
  if (const std::optional<std::vector<io::ProblemRecord>> plain = io::detail::parse_plain_problems(text)) {
    ++d.plain;
    ASSERT_TRUE(ref.ok()) << "plain reader accepted what yaml-cpp refuses (" << ref.error.message << "):\n" << text;
    ASSERT_EQ(differ(*plain, ref.value), "") << text;
  }
  const Result<std::vector<io::ProblemRecord>, io::IoFailure> got = io::parse_problem_file(text, false, "t.yaml");
  ASSERT_EQ(got.ok(), ref.ok()) << text;
  if (got.ok()) ASSERT_EQ(differ(got.value, ref.value), "") << text;
  else ASSERT_EQ(got.error.message, ref.error.message) << text;
}
std::string read_all(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(ProblemFile, PlainFormReaderDecidesWhatYamlCppDecides) {
  std::vector<std::string> bases;
  for (const char* f : {"good.yaml", "limits.yaml", "bad_default.yaml", "bad_id.yaml", "bad_value.yaml", "duplicate_id.yaml", "unknown_key.yaml"})
    bases.push_back(read_all(kDir + f));
  bases.push_back(read_all(FIVEBAR_BUNDLED_DATA_DIR "/problems_example.yaml"));
  {  // written by write_problems_yaml, options of every type, as --generate writes them
    std::vector<io::ProblemRecord> recs(6);
    for (size_t i = 0; i < recs.size(); ++i) {
      io::ProblemRecord& p = recs[i];
      p.id = "p" + std::to_string(i);
      p.start = Vec2(0.1 + 1e-3 * i, 0.3), p.end = Vec2(-0.0, 0.1 / 3);
      p.singular = Vec2(0.0553109645, 0.2);
      p.singular_auto = i == 1, p.singular_segment = i == 2;
      io::ProblemValue t, k, b, n;
      t.type = io::ProblemValueType::number, t.number = 0.76401994728301192;
      k.type = io::ProblemValueType::integer, k.number = 12;
      b.type = io::ProblemValueType::boolean, b.number = 1;
      n.type = io::ProblemValueType::name, n.text = "nlopt";
      p.options = {{"t_cross", t}, {"degree", k}, {"snap", b}, {"solver", n}};
    }
    std::ostringstream os;
    io::write_problems_yaml(os, recs, "written by the test");
    bases.push_back(os.str());
  }
  bases.push_back(  // items at column 0, comments everywhere, a blank line, defaults after problems
      "# c\nproblems:\n- id: a   # trailing\n  start: [0.1, 0.3]\n\n  end: [+0, 1e-1]\n  singular: auto\n"
      "  # inside\n- id: B.2\n  start: [ 0.1 ,0.3 ]\n  end: [0, 0.1]\n  optimize: torque\n"
      "defaults:\n    duration: 2\n    rest_acceleration: false\nformat: fivebar-problems\n");
  bases.push_back("problems:\n  - id: x\n    start: [0.1, 0.3]\n    end: [0, 0.1]\n    t_cross: [0.5]\n");  // a list where a time is
  bases.push_back(  // every option type in the defaults, auto and segment crossings, comments after values
      "format: fivebar-problems  # c\ndefaults:\n  t_cross: 0.5\n  degree: 10\n  snap: false\n  solver: ipopt\n"
      "  criterion: wp_zero\nproblems:\n  - id: a\n    start: [0.1, 0.3]  # m\n    singular: auto\n    end: [0, 0.1]\n"
      "  - id: b\n    start: [0.1, 0.3]\n    end: [0, 0.1]\n    optimize: peak\n    max_iter: 50\n");
  Decisions d;
  std::vector<bool> accepted;
  for (const std::string& b : bases) {
    const long before = d.plain;
    expect_same_decision(b, d);
    accepted.push_back(d.plain > before);
  }
  EXPECT_GE(d.plain, 4) << "the plain reader should accept the written and hand-written files";
  // One edit each: a character deleted, inserted or replaced by one that matters to YAML, a line
  // deleted, duplicated or indented by one more or one less space.
  const std::string chars = " :-#[],'\"\t\r\n{}&*!|>~%@`?0.e+aZ";
  std::mt19937_64 rng(15);
  const long base_plain = d.plain;
  for (size_t i = 0; i < bases.size(); ++i) {
    const std::string& b = bases[i];
    for (int k = 0; k < (accepted[i] ? 3000 : 600); ++k) {  // more where the plain reader has something to decide
      std::string t = b;
      const size_t at = std::uniform_int_distribution<size_t>(0, t.size() - 1)(rng);
      const char c = chars[std::uniform_int_distribution<size_t>(0, chars.size() - 1)(rng)];
      const size_t bol = t.rfind('\n', at) == std::string::npos ? 0 : t.rfind('\n', at) + 1;
      const size_t eol = std::min(t.find('\n', at), t.size() - 1);
      switch (k % 6) {
        case 0: t.erase(at, 1); break;
        case 1: t.insert(at, 1, c); break;
        case 2: t[at] = c; break;
        case 3: t.erase(bol, eol - bol + 1); break;
        case 4: t.insert(bol, t.substr(bol, eol - bol + 1)); break;
        case 5: if (t[bol] == ' ' && (k / 6) % 2) t.erase(bol, 1); else t.insert(bol, 1, ' '); break;
      }
      expect_same_decision(t, d);
      if (HasFatalFailure()) return;
    }
  }
  // Every value of the accepted bases replaced by each token YAML reads specially (one at a time):
  // nulls, special numbers, tags, anchors, aliases, markers, quotes, flow and block indicators.
  const char* tokens[] = {"null", "Null", "NULL", "~", ".inf", "-.inf", ".nan", "+.5", "0x10", "1_000", "1e400",
                          "!!str 1", "!x", "&a 1", "*a", "<<", "? a", "---", "...", "'a'", "\"a\"", "{a: 1}",
                          "[1]", "[1, 2, 3]", "[ ]", "|", ">", "- 1", "a: b", "true", "True", "1.", "-0", "+0",
                          "auto", "segment", "a b", "%", "@", "`"};
  for (size_t i = 0; i < bases.size(); ++i) {
    if (!accepted[i]) continue;
    for (size_t at = bases[i].find(": "); at != std::string::npos; at = bases[i].find(": ", at + 1)) {
      const size_t end = bases[i].find('\n', at);
      for (const char* tok : tokens) {
        const std::string t = bases[i].substr(0, at + 2) + tok + bases[i].substr(end);
        expect_same_decision(t, d);
        if (HasFatalFailure()) return;
      }
    }
  }
  {  // beyond the yaml-cpp reader's entry cap (4.2 million): refused by both, in a comment or in blank lines
    const std::string ok = bases[0];
    expect_same_decision("# " + std::string(4'200'000, ',') + "\n" + ok, d);
    expect_same_decision(std::string(4'200'000, '\n') + ok, d);
    if (HasFatalFailure()) return;
  }
  std::printf("plain reader: %ld of %ld texts (%ld of the mutations)\n", d.plain, d.total, d.plain - base_plain);
  EXPECT_GT(d.plain - base_plain, 1000) << "the mutations should exercise the plain reader's acceptance too";
}
