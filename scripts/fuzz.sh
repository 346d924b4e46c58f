#!/usr/bin/env bash
# Fuzz every libFuzzer target fuzz/fuzz_*.cpp for SECONDS each (`make fuzz` = build-fuzz 60).
#
#   scripts/fuzz.sh BUILD_DIR [SECONDS]
#
# Configures BUILD_DIR with clang and -DFRACFSI_FUZZ=ON (library instrumented with
# -fsanitize=fuzzer-no-link,address,undefined; see the end of CMakeLists.txt), builds the fuzz
# targets only, and runs each with
#   * seeds: the files matched by the globs in fuzz/<target>.seeds (one per line, relative to the
#     source tree), or else every file below data/meshes;
#   * the dictionary fuzz/<target>.dict if there is one;
#   * a corpus kept in BUILD_DIR/corpus/<target> (it grows across runs);
#   * findings (crash-*, leak-*, timeout-*, oom-*) written to BUILD_DIR/artifacts/<target>-*.
# Extra libFuzzer flags: FUZZ_ARGS="-max_len=65536 ..."; build parallelism: JOBS (default 2).
# Exit status 0 when no target found anything, 1 otherwise (logs: BUILD_DIR/logs/<target>.log).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS]}
secs=${2:-60}
jobs=${JOBS:-2}

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (make bench-deps installs clang, libclang-rt-14-dev)" >&2; exit 2; }

targets=()
for f in "$src"/fuzz/fuzz_*.cpp; do
  [ -e "$f" ] && targets+=("$(basename "$f" .cpp)")
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no fuzz/fuzz_*.cpp targets" >&2; exit 2; }

echo "fuzz: configuring $build (clang, FRACFSI_FUZZ=ON)"
mkdir -p "$build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DFRACFSI_FUZZ=ON >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 2; }
echo "fuzz: building ${targets[*]}"
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build/artifacts" "$build/logs"
failed=()
summary=()
shopt -s nullglob globstar
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  seeds="$build/seeds/$t"
  rm -rf "$seeds"
  mkdir -p "$corpus" "$seeds"
  if [ -f "$src/fuzz/$t.seeds" ]; then
    while read -r glob; do
      case $glob in '' | '#'*) continue ;; esac
      for f in "$src"/$glob; do [ -f "$f" ] && cp "$f" "$seeds/"; done
    done <"$src/fuzz/$t.seeds"
  else
    find "$src/data/meshes" -type f -exec cp {} "$seeds/" \; 2>/dev/null || true
  fi
  dict=()
  [ -f "$src/fuzz/$t.dict" ] && dict=("-dict=$src/fuzz/$t.dict")
  log="$build/logs/$t.log"
  echo "fuzz: $t for ${secs}s ($(ls "$seeds" | wc -l) seeds, corpus $(ls "$corpus" | wc -l) files)"
  set +e
  # shellcheck disable=SC2086
  "$build/fuzz/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "${dict[@]}" ${FUZZ_ARGS:-} \
    "$corpus" "$seeds" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    summary+=("$t: FOUND A PROBLEM (exit $rc) after ${execs:-?} runs; see $log and $build/artifacts/$t-*")
    grep -m1 -E "ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|==ERROR|SUMMARY" "$log" | sed 's/^/    /' || true
  else
    summary+=("$t: ok, ${execs:-?} runs in ${secs}s, corpus $(ls "$corpus" | wc -l) files")
  fi
done
echo "fuzz: summary"
printf '  %s\n' "${summary[@]}"
[ ${#failed[@]} -eq 0 ]
