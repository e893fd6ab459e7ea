#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in a separate clang build
# (PLATOON_FUZZ=ON: ASan + UBSan + coverage instrumentation), replays every
# input of tests/fuzz/regressions/<name>/, then runs each fuzzer for a bounded
# time on its seed corpus. Exit 0 only if nothing crashed, leaked, timed out
# or ran out of memory. Writes nothing into the source tree: the build, the
# grown corpora, scratch files and crash artifacts all go under --build.
#
#   run_fuzz.sh [--source DIR] [--build DIR] [--seconds N] [--jobs N]
#               [--cmake PATH] [--only NAME[,NAME...]] [-- extra libFuzzer flags]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_dir="$(cd "$here/../.." && pwd)"
build_dir=""
seconds=15
jobs=2
cmake_bin="cmake"
only=""
extra=()
all_fuzzers=(scenario profile trace can dbc)

while [[ $# -gt 0 ]]; do
  case "$1" in
    --source) source_dir="$(cd "$2" && pwd)"; shift 2 ;;
    --build) build_dir="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --cmake) cmake_bin="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "run_fuzz.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -n "$build_dir" ]] || build_dir="$source_dir/build/fuzz-clang"
mkdir -p "$build_dir"
build_dir="$(cd "$build_dir" && pwd)"
fuzzers=("${all_fuzzers[@]}")
[[ -z "$only" ]] || IFS=, read -r -a fuzzers <<< "$only"

command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }

t0=$SECONDS
echo "== configure + build (clang, ASan+UBSan+fuzzer) in $build_dir"
"$cmake_bin" -S "$source_dir" -B "$build_dir" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLATOON_FUZZ=ON -DPLATOON_WARNINGS_AS_ERRORS=OFF -DPLATOON_BUILD_TESTS=OFF \
  -DPLATOON_BUILD_BENCH=OFF > "$build_dir/run_fuzz-configure.log" 2>&1 \
  || { cat "$build_dir/run_fuzz-configure.log"; echo "run_fuzz.sh: configure failed" >&2; exit 1; }
"$cmake_bin" --build "$build_dir" --target platoon_fuzzers -j"$jobs" > "$build_dir/run_fuzz-build.log" 2>&1 \
  || { tail -50 "$build_dir/run_fuzz-build.log"; echo "run_fuzz.sh: build failed" >&2; exit 1; }
echo "   done in $((SECONDS - t0)) s"

# Every path below is absolute; libFuzzer's own files (-jobs writes
# fuzz-N.log into the working directory) stay in the build tree.
mkdir -p "$build_dir/fuzz-logs"
cd "$build_dir/fuzz-logs"
export TMPDIR="$build_dir/fuzz-tmp"
rm -rf "$TMPDIR"; mkdir -p "$TMPDIR"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
failed=()
summary=()

for name in "${fuzzers[@]}"; do
  bin="$build_dir/bin/fuzz_$name"
  [[ -x "$bin" ]] || { echo "run_fuzz.sh: no fuzzer $name ($bin)" >&2; exit 2; }
  seeds="$source_dir/tests/fuzz/corpus/$name"
  work="$build_dir/fuzz-corpus/$name"       # grown corpus, kept between runs
  artifacts="$build_dir/fuzz-artifacts/$name"
  log="$build_dir/fuzz-logs/$name.log"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  common=(-timeout=5 -rss_limit_mb=2048 -artifact_prefix="$artifacts/")

  regressions=()
  if [[ -d "$source_dir/tests/fuzz/regressions/$name" ]]; then
    while IFS= read -r -d '' f; do regressions+=("$f"); done \
      < <(find "$source_dir/tests/fuzz/regressions/$name" -type f -print0 | sort -z)
  fi
  if [[ ${#regressions[@]} -gt 0 ]]; then
    if "$bin" "${common[@]}" "${regressions[@]}" > "$log.regressions" 2>&1; then
      summary+=("$name: ${#regressions[@]} regression input(s) replayed, ok")
    else
      failed+=("$name (regression replay)")
      summary+=("$name: REGRESSION REPLAY FAILED, see $log.regressions")
      tail -40 "$log.regressions"
    fi
  fi

  echo "== fuzz_$name for ${seconds} s"
  rc=0
  "$bin" "${common[@]}" -max_total_time="$seconds" -print_final_stats=1 "${extra[@]}" \
    "$work" "$seeds" > "$log" 2>&1 || rc=$?
  done_line="$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  cov="$(sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\) corp: \([^ ]*\).*/cov \1, ft \2, corpus \3/p' <<< "$done_line")"
  if [[ $rc -ne 0 ]]; then
    failed+=("$name")
    summary+=("$name: FAILED (exit $rc) after ${execs:-?} execs; log $log")
    grep -E 'CONTRACT VIOLATION|ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error|Test unit written' "$log" | head -10 || true
    tail -60 "$log"
  else
    summary+=("$name: ok, ${execs:-?} execs, ${rate:-?} exec/s, ${cov:-no stats}")
  fi
done

echo "== summary ($((SECONDS - t0)) s)"
printf '   %s\n' "${summary[@]}"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "run_fuzz.sh: FAILED: ${failed[*]} (crash inputs under $build_dir/fuzz-artifacts/)" >&2
  exit 1
fi
