#!/usr/bin/env bash
# Configures and builds ccert into build/ (or $CCERT_BUILD_DIR).
# Arguments go to `cmake --build` (e.g. --target ccert); extra configure options can be
# given in $CCERT_CMAKE_ARGS. Warnings are errors when CI=true.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CCERT_BUILD_DIR:-$root/build}
# Warnings are errors in CI unless CCERT_WERROR says otherwise (the sanitizer build turns it
# off: GCC 12 raises false -Wmaybe-uninitialized inside <regex> under ASan).
werror=${CCERT_WERROR:-OFF}
[[ "${CI:-}" == true && -z "${CCERT_WERROR:-}" ]] && werror=ON
# shellcheck disable=SC2086
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCCERT_WERROR=$werror ${CCERT_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)" "$@"
