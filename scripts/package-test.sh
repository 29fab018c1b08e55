#!/usr/bin/env bash
# Tests the installed ccert (issue 16, packaging):
#   1. With --install (ctest's package.install_and_consume): `cmake --install BUILD --prefix TMP`, then a consumer project outside the tree
#      (tests/package/consumer) finds it with find_package(ccert), builds against ccert::analyzer
#      and ccert::reports and certifies a bundled case; the installed `ccert` checks the
#      installed copy of the same case.
#   2. With --deb (CI): `cpack -G DEB` in BUILD, `apt-get install` of the package (apt resolves
#      its dependencies), `ccert check` of a case from /usr/share/ccert, then the package is
#      removed again. Needs root or sudo.
# Usage: scripts/package-test.sh BUILD_DIR [--install] [--deb]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:?usage: package-test.sh BUILD_DIR [--install] [--deb]}" && pwd)
shift
install=false deb=false
for arg in "$@"; do
  case "$arg" in
    --install) install=true ;;
    --deb) deb=true ;;
    *) echo "package-test: unknown option $arg" >&2; exit 2 ;;
  esac
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case_file=cases/03_case_study_2_reformulated.yaml

if $install; then
  cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
  cmake -S "$root/tests/package/consumer" -B "$tmp/consumer" -G Ninja \
    -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tmp/consumer" >/dev/null
  "$tmp/consumer/consumer" "$root/$case_file"
  "$tmp/prefix/bin/ccert" check "$tmp/prefix/share/ccert/$case_file" --report-dir "$tmp/report" -q
  test -s "$tmp/report/report.json"
  grep -q '^\.TH CCERT 1' "$tmp/prefix/share/man/man1/ccert.1"
  grep -q 'simulate' "$tmp/prefix/share/bash-completion/completions/ccert"
  echo "package-test: install into a prefix, find_package(ccert) and the installed ccert work"
fi

if $deb; then
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo=sudo
  (cd "$build" && cpack -G DEB >/dev/null)
  package=$(ls "$build"/ccert_*.deb | head -1)
  dpkg-deb --field "$package" Package Version Depends
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y -qq --no-install-recommends "$package" >/dev/null
  /usr/bin/ccert --version
  man -w ccert >/dev/null 2>&1 || test -s /usr/share/man/man1/ccert.1
  /usr/bin/ccert check "/usr/share/ccert/$case_file" --report-dir "$tmp/deb-report" -q
  test -s "$tmp/deb-report/report.json"
  $sudo apt-get remove -y -qq ccert >/dev/null
  echo "package-test: $package installs with apt and its ccert certifies $case_file"
fi
