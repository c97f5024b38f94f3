#!/usr/bin/env bash
# The installed package (README "Using the library"): cmake --install to a temporary prefix, then
# examples/ as an out-of-tree consumer with find_package(fivebar REQUIRED), built and run; a consumer
# of planner and control alone finds no solver and no yaml-cpp; the installed tools find their data.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$(realpath "$1") src=$(realpath "$2")
source "$(dirname "$0")/cli_lib.sh"
prefix=$tmp/prefix

check "install" 0 "" cmake --install "$build" --prefix "$prefix"
for f in include/fivebar/planner/plan.hpp include/fivebar/control/ctc.hpp include/fivebar/model/result.hpp \
         lib/libfivebar_planner.a lib/libfivebar_control.a lib/libfivebar_optimize.a lib/cmake/fivebar/fivebarConfig.cmake \
         lib/cmake/fivebar/fivebarConfigVersion.cmake lib/cmake/fivebar/fivebarTargets.cmake bin/fivebar-plan \
         bin/fivebar-sim share/fivebar-plan/fivebar_ifma.yaml share/fivebar-plan/scripts/plot-trajectory \
         share/fivebar-plan/scripts/fivebar_plot.py; do
  ok "installed $f" "[ -f '$prefix/$f' ]"
done
ok "no private header installed" "! find '$prefix/include' -name text.hpp -o -name file_error.hpp -o -name yaml_read.hpp -o -name crossing_problem.hpp -o -name solvers.hpp | grep -q ."
ok "fivebar-sim links no solver" "! ldd '$prefix/bin/fivebar-sim' | grep -qiE 'ipopt|nlopt|mumps'"
# The solvers are a module that fivebar-plan loads only to optimise (README "Installed files").
module=$(find "$prefix/lib" -name fivebar-solvers.so)
ok "solver module installed" "[ -n '$module' ] && [ -f '$module' ]"
ok "fivebar-plan links no solver" "! ldd '$prefix/bin/fivebar-plan' | grep -qiE 'ipopt|nlopt|mumps|blas|gfortran'"
module_deps=$(ldd "$module")  # not piped into grep -q: with pipefail, ldd's SIGPIPE would fail the check
ok "the solver module links Ipopt and NLopt" "grep -qi ipopt <<<\"\$module_deps\" && grep -qi nlopt <<<\"\$module_deps\""
ok "fivebar-plot-trajectory command" "[ -x '$prefix/bin/fivebar-plot-trajectory' ] && '$prefix/bin/fivebar-plot-trajectory' --help >/dev/null"

# The examples as a consumer of the installed package.
check "configure the consumer" 0 "" cmake -S "$src/examples" -B consumer -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
check "build the consumer" 0 "" cmake --build consumer -j2
check "plan_and_simulate" 0 "" consumer/plan_and_simulate "$prefix/share/fivebar-plan/fivebar_ifma.yaml"
ok "plan_and_simulate verdicts" "grep -q 'nominal plant: VALIDATED' out.txt && grep -q 'sampled: 251 samples at 250 Hz' out.txt"
check "embed_controller" 0 "" consumer/embed_controller
ok "no allocation in the control loop" "grep -q '; 0 allocations in the loop' out.txt"
ok "embed_controller loads no solver and no yaml-cpp" "! ldd consumer/embed_controller | grep -qiE 'ipopt|nlopt|yaml|mumps'"

# planner + control alone: the package finds neither Ipopt, NLopt nor yaml-cpp.
mkdir -p minimal
cat > minimal/CMakeLists.txt <<'C'
cmake_minimum_required(VERSION 3.20)
project(minimal LANGUAGES CXX)
find_package(fivebar 0.1 REQUIRED COMPONENTS planner control)
add_executable(minimal main.cpp)
target_link_libraries(minimal PRIVATE fivebar::planner fivebar::control)
C
cat > minimal/main.cpp <<'C'
#include <cstdio>
#include <fivebar/control/ctc.hpp>
#include <fivebar/planner/plan.hpp>
int main() {
  fivebar::Robot r;
  r.geometry = {0.2822, 0.2130, 0.1888, 0.1878, 0.2130};
  r.dynamics = {0.40, 1.83e-2, 1.96e-2, 2.94, 2.95, 6.76, 6.75};
  const auto p = fivebar::plan(r, fivebar::PlanRequest{});
  std::printf("%s %d\n", fivebar::to_string(p.error.kind), p.value.check.crossings);
  return p.ok() ? 0 : 1;
}
C
check "configure planner + control" 0 "" cmake -S minimal -B minimal/build -DCMAKE_PREFIX_PATH="$prefix"
ok "no solver or yaml-cpp searched" "! grep -qiE '^(yaml-cpp_DIR|NLopt_DIR|IPOPT_FOUND)' minimal/build/CMakeCache.txt"
check "build planner + control" 0 "" cmake --build minimal/build
check "run planner + control" 0 "" minimal/build/minimal
ok "planner + control plans" "grep -q '^ok 1$' out.txt"
ok "planner + control links no solver and no yaml-cpp" "! ldd minimal/build/minimal | grep -qiE 'ipopt|nlopt|yaml|mumps'"

# The version file and the component list are enforced.
sed -i 's/find_package(fivebar 0.1 REQUIRED COMPONENTS planner control)/find_package(fivebar 9.9 REQUIRED COMPONENTS planner)/' minimal/CMakeLists.txt
check "a newer version is refused" 1 "" cmake -S minimal -B minimal/v9 -DCMAKE_PREFIX_PATH="$prefix"
sed -i 's/find_package(fivebar 9.9 REQUIRED COMPONENTS planner)/find_package(fivebar REQUIRED COMPONENTS nonsense)/' minimal/CMakeLists.txt
check "an unknown component is refused" 1 "" cmake -S minimal -B minimal/bad -DCMAKE_PREFIX_PATH="$prefix"
ok "unknown component named" "grep -q \"unknown component 'nonsense'\" err.txt out.txt"

# The installed tools find their robot under the prefix.
check "installed fivebar-plan" 0 "share/fivebar-plan/fivebar_ifma.yaml" \
  "$prefix/bin/fivebar-plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o p.yaml
check "installed fivebar-sim" 0 "VALIDATED" "$prefix/bin/fivebar-sim" p.yaml
# The installed plot script finds the installed fivebar-plan (for the workspace) and its module.
check "installed plan as CSV" 0 "" "$prefix/bin/fivebar-plan" -q --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o p.csv
check "installed sim log" 0 "" "$prefix/bin/fivebar-sim" -q p.csv --log s.csv
# The hand-off recipe (README "Hand-off to a controller"): the consumer's 250 Hz loop on that CSV.
check "handoff_controller on the installed plan" 0 "" consumer/handoff_controller p.csv
ok "handoff_controller summary" "grep -qE '^handoff_controller: 251 rows at 250 Hz, .* 0 allocations in the loop$' out.txt"
check "installed plot-trajectory --paper" 0 "" env -u FIVEBAR_PLAN PATH=/usr/bin:/bin \
  "$prefix/bin/fivebar-plot-trajectory" p.csv --paper --sim s.csv --dpi 50 -o paper.pdf -o paper.png
ok "installed --paper figures" "[ -s paper-3.pdf ] && [ -s paper-4.pdf ] && [ -s paper-3.png ] && [ -s paper-4.png ]"
check "installed fivebar-plan optimises" 0 "" "$prefix/bin/fivebar-plan" --start 0.1,0.3 --singular 0.0553109645,0.2 \
  --end 0,0.1 --optimize torque --solver nlopt -o o.yaml -q
ok "the optimum is written" "grep -q '^optimization:' o.yaml"
# A relocated prefix finds its module beside its tools; without it, the error names the file.
cp -a "$prefix" moved
check "relocated fivebar-plan optimises" 0 "" moved/bin/fivebar-plan --start 0.1,0.3 --singular 0.0553109645,0.2 \
  --end 0,0.1 --optimize torque --solver nlopt -o o2.yaml -q
rm "moved/${module#$prefix/}" "$module"
check "a missing solver module is named" 3 "fivebar-solvers.so" moved/bin/fivebar-plan --start 0.1,0.3 \
  --singular 0.0553109645,0.2 --end 0,0.1 --optimize torque -o o3.yaml
check "a plan needs no solver module" 0 "" moved/bin/fivebar-plan --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o p3.csv -q
finish
