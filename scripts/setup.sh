#!/usr/bin/env bash
# Installs the Debian 12 packages fivebar-plan needs. Non-interactive, idempotent, quiet when all is there.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev
      libyaml-cpp-dev libcli11-dev libgtest-dev libbenchmark-dev python3 python3-matplotlib python3-numpy
      python3-yaml  # the plot scripts (scripts/fivebar_plot.py)
      python3-pandas  # the README's CSV snippets
      clang libclang-rt-14-dev  # clang + libFuzzer: scripts/fuzz.sh
      libmujoco-dev libqhull-dev  # the optional MuJoCo engine (docs/mujoco.md); its CMake config needs qhull
      help2man lintian file)  # the man pages and the Debian packages (cpack, dpkg-shlibdeps; docs/install.md)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "setup: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
