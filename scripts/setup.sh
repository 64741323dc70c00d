#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the host need. Idempotent:
# a machine that already has them only pays for one dpkg query.
set -euo pipefail
PKGS=(build-essential cmake ninja-build ccache pkg-config git
      libeigen3-dev libfcl-dev libembree-dev libassimp-dev coinor-libipopt-dev
      libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev
      libcairo2-dev libfontconfig-dev fonts-dejavu-core
      mono-mcs mono-runtime libmono-system-core4.0-cil
      # run --video encodes with ffmpeg; the report.html test opens the page in chromium.
      # Both are optional at run time (clear message / skipped test without them) but CI
      # installs them so those paths are tested: about 45 s and 25 s of apt-get here.
      ffmpeg chromium patchelf
      nodejs  # the AR.Drone interop suite runs node-ar-drone (tests/interop)
      clang libclang-rt-14-dev)  # clang: the sanitizer + libFuzzer build (scripts/fuzz.sh)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm for the interop suite's `npm install ar-drone`. Debian's nodejs lacks it; NodeSource's
# nodejs bundles it (and conflicts with Debian's npm), so install it only when missing.
if ! command -v npm > /dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm
fi
