#!/usr/bin/env bash
# Runs each libFuzzer target of a build configured with -DCCERT_BUILD_FUZZERS=ON for a fixed
# number of executions, one after the other, and fails when one finds a crash, a leak, a
# timeout or an out-of-memory input. .ci/run runs it briefly; run it longer locally:
#   scripts/fuzz.sh BUILD_DIR [RUNS [FUZZER...]]     (default 20000 runs, every fuzzer)
# Seeds: tests/fuzz/corpus/<fuzzer>/ (valid inputs, reproducers of past crashes), plus the
# bundled cases or robots and, for the certificate fuzzer, a certificate `ccert check` writes;
# large reproducers are generated here rather than checked in. Inputs the run finds go to
# $CCERT_FUZZ_DIR/<fuzzer>/corpus/ (default BUILD_DIR/fuzz; emptied on every run); a crashing
# input is written to $CCERT_FUZZ_DIR/<fuzzer>/ and named in the failure message (replay:
# FUZZER FILE).
# CCERT_FUZZ_ARGS: extra libFuzzer flags (e.g. -max_total_time=600), word-split on purpose.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:?usage: scripts/fuzz.sh BUILD_DIR [RUNS [FUZZER...]]}" && pwd)
runs=${2:-20000}
shift $(($# < 2 ? $# : 2))
fuzzers=("$@")
[[ ${#fuzzers[@]} -eq 0 ]] && fuzzers=(expression_fuzzer case_file_fuzzer urdf_fuzzer certificate_fuzzer)

# Seeds beyond the checked-in corpus, into directory $2 for fuzzer $1.
extra_seeds() {
  local name=$1 dir=$2 i sum deep
  case $name in
    expression_fuzzer | case_file_fuzzer)
      # A sum of 2000 terms, 10 times the depth limit (a 20,000-term one crashed the binder by
      # recursion; the limit is checked while parsing, so this one reaches the same code).
      sum="u[0] <= q[0]"
      for ((i = 0; i < 2000; ++i)); do sum+=" + q[0]"; done
      if [[ $name == expression_fuzzer ]]; then
        printf ' %s' "$sum" >"$dir/long_sum"
      else
        cp "$root"/cases/*.yaml "$dir/"
        sed "s/^control_constraints:\$/control_constraints:\n  - name: long_sum\n    for_each: none\n    expression: \"$sum\"/" \
          "$root/cases/01_case_study_1.yaml" >"$dir/long_sum.yaml"
      fi
      ;;
    urdf_fuzzer)
      cp "$root"/cases/robots/*.urdf "$dir/"
      # 2000 nested elements, 20 times the depth limit (40,000 overflowed TinyXML's recursive
      # parser; the depth is checked on the text before TinyXML parses it).
      deep='<robot name="r">'
      for ((i = 0; i < 2000; ++i)); do deep+="<a>"; done
      printf '%s\n' "$deep" >"$dir/deep_nesting.urdf"
      ;;
    certificate_fuzzer)
      # The certificate of the fuzzer's case, as written and with CRLF line ends.
      if [[ -x "$build/bin/ccert" ]]; then
        rm -rf "$dir/../report"
        "$build/bin/ccert" check "$root/cases/01_case_study_1.yaml" --report-dir "$dir/../report" \
          --format json --max-boxes 20000 >/dev/null 2>&1 || true
        if [[ -f "$dir/../report/certificate.txt" ]]; then
          cp "$dir/../report/certificate.txt" "$dir/case_study_1.txt"
          sed 's/$/\r/' "$dir/case_study_1.txt" >"$dir/case_study_1_crlf.txt"
        fi
      fi
      ;;
  esac
}

failed=()
for name in "${fuzzers[@]}"; do
  binary="$build/tests/fuzz/$name"
  [[ -x "$binary" ]] || { echo "fuzz: $binary not built (configure with -DCCERT_BUILD_FUZZERS=ON)" >&2; exit 2; }
  work="${CCERT_FUZZ_DIR:-$build/fuzz}/$name"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/seeds"
  extra_seeds "$name" "$work/seeds"
  dict="$root/tests/fuzz/${name%_fuzzer}.dict"
  [[ $name == expression_fuzzer ]] && dict="$root/tests/fuzz/case_file.dict"
  # -max_len: inputs up to the fuzzers' own 64 KB cap (libFuzzer's default is 4 KB).
  # shellcheck disable=SC2086
  if "$binary" -runs="$runs" -max_len=65536 -timeout=30 -rss_limit_mb=2560 -dict="$dict" \
    -artifact_prefix="$work/" -print_final_stats=1 ${CCERT_FUZZ_ARGS:-} \
    "$work/corpus" "$root/tests/fuzz/corpus/$name" "$work/seeds" >"$work/log.txt" 2>&1; then
    status=ok
  else
    status=FAILED
    failed+=("$name")
  fi
  # The last status line (#N DONE/pulse cov: ft: corp: exec/s:) and the final statistics.
  last=$(grep -E '^#[0-9]+' "$work/log.txt" | tail -1 || true)
  secs=$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$work/log.txt" | grep -oE '[0-9]+ second' || true)
  echo "fuzz: $name $status: ${last:-no status line} (${secs:-?}s)"
  if [[ $status == FAILED ]]; then
    tail -40 "$work/log.txt" >&2
    ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* 2>/dev/null >&2 || true
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz: ${failed[*]} failed; logs in ${CCERT_FUZZ_DIR:-$build/fuzz}/<fuzzer>/log.txt" >&2
  exit 1
fi
