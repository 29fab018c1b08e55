#!/usr/bin/env bash
# Configures and builds ccert into build/ (or $CCERT_BUILD_DIR). Extra arguments go to cmake.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CCERT_BUILD_DIR:-$root/build}
werror=OFF
[[ "${CI:-}" == true ]] && werror=ON
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCCERT_WERROR=$werror "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
