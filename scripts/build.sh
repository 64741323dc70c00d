#!/usr/bin/env bash
# Configure and build into build/ (or $DC_BUILD_DIR). Extra arguments go to cmake configure.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/setup.sh"
build="${DC_BUILD_DIR:-$here/build}"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  # Paths under the clone are hashed relative to it, so a fresh clone in another folder
  # (CI) reuses the objects an earlier build compiled.
  export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=1
fi
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${DC_BUILD_TYPE:-Release}" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
