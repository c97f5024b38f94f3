// Workspace analysis (model/workspace.hpp): the whole grid classification, labelling, boundary
// refinement, locus and links for the IFMA robot (bench/README.md has the figures).
#include <benchmark/benchmark.h>

#include <cstdio>

#include <fivebar/model/workspace.hpp>

using namespace fivebar;

static void BM_WorkspaceAnalysis(benchmark::State& st) {
  const Geometry g{0.2822, 0.2130, 0.1888, 0.1878, 0.2130};
  WorkspaceOptions o;
  o.resolution = static_cast<double>(st.range(0)) * 1e-4;  // 0.1 mm units
  for (auto _ : st) {
    Result<Workspace, WorkspaceFailure> r = analyze_workspace(g, WorkingMode{}, o);
    benchmark::DoNotOptimize(r.value.gain_percent);
  }
  char label[64];
  std::snprintf(label, sizeof label, "%g mm grid, refine %d", o.resolution * 1e3, o.refine);
  st.SetLabel(label);
}
BENCHMARK(BM_WorkspaceAnalysis)->Arg(20)->Arg(10)->Arg(5)->Unit(benchmark::kMillisecond);
