// Hot paths of the file readers (README "Bad input"; bench/README.md has the figures): a
// trajectory CSV and YAML from text, and a CSV problem file, each per row.
#include <benchmark/benchmark.h>

#include <sstream>

#include <fivebar/io/problem_file.hpp>
#include <fivebar/io/trajectory_file.hpp>
#include <fivebar/planner/plan.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {
using bench::bundled;

// The bundled example sampled at 10 kHz: 10,001 rows of all 17 columns.
std::vector<Sample> example_samples(const Robot& r) {
  const Plan p = bench::checked(plan(r, PlanRequest{}));
  std::vector<Sample> s;
  sample(r, p.trajectory, 1e4, s);
  return s;
}
}  // namespace

static void BM_ReadTrajectoryCsv10k(benchmark::State& st) {
  const Robot r = bundled();
  std::ostringstream os;
  io::write_csv(os, example_samples(r));
  const std::string text = os.str();
  for (auto _ : st) {
    auto t = io::parse_trajectory(text, io::TrajectoryFormat::csv, "bench.csv");
    benchmark::DoNotOptimize(t.value.samples.data());
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * text.size()));
  st.SetItemsProcessed(st.iterations() * 10001);
}
BENCHMARK(BM_ReadTrajectoryCsv10k)->Unit(benchmark::kMillisecond);

static void BM_ReadTrajectoryYaml10k(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = bench::checked(plan(r, PlanRequest{}));
  std::ostringstream os;
  io::write_yaml(os, io::TrajectoryYamlMeta{"fivebar_ifma.yaml", r, "bench", "", 0, {}}, p.trajectory, example_samples(r));
  const std::string text = os.str();
  for (auto _ : st) {
    auto t = io::parse_trajectory(text, io::TrajectoryFormat::yaml, "bench.yaml");
    if (!t.ok()) st.SkipWithError(t.error.message.c_str());
    benchmark::DoNotOptimize(t.value.samples.data());
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * text.size()));
  st.SetItemsProcessed(st.iterations() * 10001);
}
BENCHMARK(BM_ReadTrajectoryYaml10k)->Unit(benchmark::kMillisecond);

namespace {
std::vector<io::ProblemRecord> problem_records() {  // 10,000 problems, poses only
  std::vector<io::ProblemRecord> records(10000);
  for (size_t i = 0; i < records.size(); ++i) {
    records[i].id = "p" + std::to_string(i);
    records[i].start = Vec2(0.1, 0.3), records[i].singular = Vec2(0.0553109645, 0.2), records[i].end = Vec2(0, 0.1);
  }
  return records;
}
}  // namespace

static void BM_ReadProblemsCsv10k(benchmark::State& st) {
  std::ostringstream os;
  io::write_problems_csv(os, problem_records());
  const std::string text = os.str();
  for (auto _ : st) {
    auto p = io::parse_problem_file(text, true, "bench.csv");
    if (!p.ok()) st.SkipWithError(p.error.message.c_str());
    benchmark::DoNotOptimize(p.value.data());
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * text.size()));
  st.SetItemsProcessed(st.iterations() * 10000);
}
BENCHMARK(BM_ReadProblemsCsv10k)->Unit(benchmark::kMillisecond);

// The same 10,000 problems as a YAML problem file (issue 15: ≤ 0.3 s).
static void BM_ReadProblemsYaml10k(benchmark::State& st) {
  std::ostringstream os;
  io::write_problems_yaml(os, problem_records(), "bench");
  const std::string text = os.str();
  for (auto _ : st) {
    auto p = io::parse_problem_file(text, false, "bench.yaml");
    if (!p.ok()) st.SkipWithError(p.error.message.c_str());
    benchmark::DoNotOptimize(p.value.data());
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * text.size()));
  st.SetItemsProcessed(st.iterations() * 10000);
}
BENCHMARK(BM_ReadProblemsYaml10k)->Unit(benchmark::kMillisecond);
