// Problem files: what they hold, and every error naming the file, the line and the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <fivebar/io/problem_file.hpp>

using namespace fivebar;
using namespace fivebar::io;

namespace {
const std::string kDir = FIVEBAR_TEST_DATA_DIR "/problems/";

std::string error_of(const std::string& file) {
  try {
    load_problems(kDir + file);
  } catch (const ProblemFileError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(ProblemFile, YamlDefaultsAndOverrides) {
  const std::vector<BatchProblem> p = load_problems(kDir + "good.yaml");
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
  EXPECT_TRUE(p[1].request.snap);
}

TEST(ProblemFile, CsvWithEmptyFieldsForDefaults) {
  const std::vector<BatchProblem> p = load_problems(kDir + "good.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].request.t_cross, PlanRequest{}.t_cross);
  EXPECT_FALSE(p[0].request.snap);
  EXPECT_EQ(p[1].request.t_cross, 0.45);
  EXPECT_TRUE(p[1].request.snap);
  EXPECT_EQ(p[1].line, 3);
}

TEST(ProblemFile, WrittenFilesReadBackExactly) {
  std::vector<BatchProblem> p = load_problems(kDir + "good.yaml");
  p[1].singular_auto = false;
  p[1].request.singular = Vec2(0.1 / 3, 2.0 / 7);
  for (const char* ext : {".yaml", ".csv"}) {
    const std::string path = ::testing::TempDir() + "/roundtrip" + ext;
    {
      std::ofstream os(path);
      if (std::string(ext) == ".csv") write_problems_csv(os, p);
      else write_problems_yaml(os, p, "comment");
    }
    const std::vector<BatchProblem> q = load_problems(path);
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
    const char* file;
    const char* want;
  } cases[] = {
      {"duplicate_id.yaml", "duplicate_id.yaml:6: problem 'a': duplicate id, ignoring case (first defined on line 2)"},
      {"unknown_key.yaml", "unknown_key.yaml:6: problems[0].speed: unknown key 'speed'"},
      {"bad_value.yaml", "bad_value.yaml:5: problem 'a'.end[1]: must be finite, got '.nan'"},
      {"bad_default.yaml", "bad_default.yaml:2: defaults.vanish: must be in 0..6, got '9'"},
      {"bad_id.yaml", "bad_id.yaml:2: problem '../escape': id must be letters, digits"},
      {"duplicate_id.csv", "duplicate_id.csv:3: problem 'a': duplicate id, ignoring case (first defined on line 2)"},
      {"bad_number.csv", "bad_number.csv:2: problem 'a': end_x: expected a finite number, got 'zero'"},
      {"unknown_column.csv", "unknown_column.csv:1: unknown column 'speed'"},
      {"missing.yaml", "missing.yaml: cannot open file"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.file);
    EXPECT_NE(e.find(c.want), std::string::npos) << c.file << ": " << e;
  }
}
