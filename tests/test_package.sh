#!/usr/bin/env bash
# The Debian packages (cpack -G DEB, cmake/fivebar_package.cmake): fivebar and libfivebar-dev built
# from BUILD_DIR, unpacked into a temporary root (dpkg-deb -x); the unpacked fivebar-plan plans the
# example with its own data and fivebar-sim replays it; a find_package consumer and a pkg-config
# consumer build against the unpacked libfivebar-dev and run; lintian reports no error (E:).
# Usage: test_package.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$(realpath "$1") src=$(realpath "$2")
source "$(dirname "$0")/cli_lib.sh"
root=$tmp/root

check "cpack -G DEB" 0 "" cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/pkg"
cat out.txt | grep -E 'package:|generated' || true
deb_tools=$(ls "$tmp"/pkg/fivebar_*.deb 2>/dev/null | head -1)
deb_dev=$(ls "$tmp"/pkg/libfivebar-dev_*.deb 2>/dev/null | head -1)
ok "fivebar package built" '[ -s "$deb_tools" ]'
ok "libfivebar-dev package built" '[ -s "$deb_dev" ]'
for d in "$deb_tools" "$deb_dev"; do check "unpack $(basename "$d")" 0 "" dpkg-deb -x "$d" "$root"; done

# What each package holds.
list_tools=$(dpkg-deb -c "$deb_tools") list_dev=$(dpkg-deb -c "$deb_dev")
for f in ./usr/bin/fivebar-plan ./usr/bin/fivebar-sim ./usr/share/fivebar-plan/fivebar_ifma.yaml \
         ./usr/share/fivebar-plan/scripts/plot-trajectory ./usr/share/man/man1/fivebar-plan.1.gz \
         ./usr/share/man/man1/fivebar-sim.1.gz ./usr/share/bash-completion/completions/fivebar-plan \
         ./usr/share/bash-completion/completions/fivebar-sim ./usr/share/doc/fivebar/copyright fivebar-solvers.so; do
  ok "fivebar holds $f" 'grep -qF -- "$f" <<< "$list_tools"'
done
for f in ./usr/include/fivebar/planner/plan.hpp libfivebar_planner.a cmake/fivebar/fivebarConfig.cmake \
         pkgconfig/fivebar.pc ./usr/share/doc/libfivebar-dev/copyright; do
  ok "libfivebar-dev holds $f" 'grep -qF -- "$f" <<< "$list_dev"'
done
ok "headers and libraries only in libfivebar-dev" '! grep -qE "\.a$|/include/" <<< "$list_tools"'
depends=$(dpkg-deb -f "$deb_tools" Depends)
echo "fivebar Depends: $depends"
ok "fivebar depends on what its programs and module load (dpkg-shlibdeps)" \
  'grep -q libc6 <<< "$depends" && grep -q libyaml-cpp <<< "$depends" && grep -q coinor-libipopt <<< "$depends" && grep -q libnlopt0 <<< "$depends"'
ok "libfivebar-dev depends on fivebar" 'dpkg-deb -f "$deb_dev" Depends | grep -q "fivebar (="'

# The unpacked tools, with their own data (nothing of the build or source tree).
usr=$root/usr
check "unpacked fivebar-plan plans the example with its data" 0 "$usr/share/fivebar-plan/fivebar_ifma.yaml" \
  env -u FIVEBAR_DATA_DIR "$usr/bin/fivebar-plan" --start 0.1,0.3 --singular 0.0553109645,0.2 --end 0,0.1 -o ex.csv
check "unpacked fivebar-sim validates it" 0 "VALIDATED" env -u FIVEBAR_DATA_DIR "$usr/bin/fivebar-sim" ex.csv
check "unpacked fivebar-plan optimises with its module" 0 "" "$usr/bin/fivebar-plan" --start 0.1,0.3 \
  --singular 0.0553109645,0.2 --end 0,0.1 --optimize torque --solver nlopt -q -o o.yaml
check "unpacked --version" 0 "" "$usr/bin/fivebar-plan" --version
ok "--version names the commit and the optional parts" 'grep -q "^fivebar-plan [0-9.]* (git commit " out.txt && grep -q "Ipopt" out.txt && grep -q "NLopt" out.txt'

# A find_package consumer (examples/plan_and_simulate.cpp) against the unpacked libfivebar-dev.
check "configure the find_package consumer" 0 "" cmake -S "$src/examples" -B consumer -DCMAKE_PREFIX_PATH="$usr" \
  -DCMAKE_BUILD_TYPE=Release -Dfivebar_DIR="$(dirname "$(find "$usr" -name fivebarConfig.cmake)")"
ok "the consumer found the unpacked package" "grep -qE '^fivebar_DIR:[A-Z]+=$usr/' consumer/CMakeCache.txt"
check "build the find_package consumer" 0 "" cmake --build consumer --target plan_and_simulate
check "run the find_package consumer" 0 "" consumer/plan_and_simulate "$usr/share/fivebar-plan/fivebar_ifma.yaml"
ok "its verdicts" "grep -q 'nominal plant: VALIDATED' out.txt"

# A pkg-config consumer: plan the example and load the bundled robot by name (FIVEBAR_DATA_DIR,
# since the package is unpacked, not installed under /usr).
mkdir -p pc && cat > pc/main.cpp <<'C'
#include <cstdio>
#include <fivebar/io/robot_file.hpp>
#include <fivebar/planner/plan.hpp>
int main() {
  const auto path = fivebar::io::default_robot_path();
  if (!path.ok()) { std::printf("%s\n", path.error.message.c_str()); return 1; }
  const auto robot = fivebar::io::load_robot(path.value);
  if (!robot.ok()) return 1;
  fivebar::PlanRequest request;
  request.start = fivebar::Vec2(0.1, 0.3); request.singular = fivebar::Vec2(0.0553109645, 0.2);
  request.end = fivebar::Vec2(0.0, 0.1);
  const auto planned = fivebar::plan(robot.value, request);
  std::printf("%s %s %d\n", path.value.c_str(), fivebar::to_string(planned.error.kind), planned.value.check.crossings);
  return planned.ok() ? 0 : 1;
}
C
pcdir=$(dirname "$(find "$usr" -name fivebar.pc)")
flags=$(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs fivebar); code=$?
inc=$(grep -oE -- "-I[^ ]*$pcdir[^ ]*" <<< "$flags" | head -1)
ok "pkg-config fivebar (exit $code): $flags" '[ "$code" = 0 ] && [ "$(realpath -m "${inc#-I}")" = "$usr/include" ]'
ok "pkg-config version" '[ "$(PKG_CONFIG_PATH=$pcdir pkg-config --modversion fivebar)" = "$(dpkg-deb -f "$deb_dev" Version)" ]'
# shellcheck disable=SC2086
check "build the pkg-config consumer" 0 "" g++ -std=c++17 -O1 pc/main.cpp -o pc/main $flags
check "run the pkg-config consumer" 0 "" env FIVEBAR_DATA_DIR="$usr/share/fivebar-plan" pc/main
ok "it planned with the unpacked data" "grep -q '^$usr/share/fivebar-plan/fivebar_ifma.yaml ok 1$' out.txt"
if [ ! -e /usr/share/fivebar-plan ] && [ ! -e /usr/local/share/fivebar-plan ]; then  # not installed here
  check "without FIVEBAR_DATA_DIR the library does not look into the source tree" 1 "" env -u FIVEBAR_DATA_DIR pc/main
  ok "... and says where it looked" "grep -q '/usr/share/fivebar-plan/fivebar_ifma.yaml' out.txt && ! grep -q '$src/data' out.txt"
fi

# lintian: no error (E:) lines.
if command -v lintian >/dev/null; then
  lintian --no-tag-display-limit "$deb_tools" "$deb_dev" > lintian.txt 2>&1
  cat lintian.txt
  ok "lintian: no error" '! grep -q "^E:" lintian.txt'
else
  echo "FAIL lintian not installed (scripts/setup.sh installs it)"; fail=$((fail + 1))
fi
finish
