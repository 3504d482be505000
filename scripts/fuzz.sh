#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang++-14, ASan + UBSan, build/fuzz) and runs each for
# SECONDS (default 60) from the seed corpora (the shipped cases/*.json and cases/points/*.json),
# after replaying the regression inputs of tests/reliability/fuzz_regressions/. Exits non-zero on
# any finding (crash, sanitizer report, leak, time-out, or an exception other than InputError);
# the input is left in build/fuzz/artifacts/<target>/. docs/reliability.md.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
bash scripts/install-fuzz-deps.sh
build=build/fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
  -DHELIWAKE_BUILD_FUZZ=ON -DHELIWAKE_BUILD_TESTS=OFF -DHELIWAKE_BUILD_BENCH=OFF -DHELIWAKE_PYTHON=OFF >/dev/null
cmake --build "$build" -j2 --target fuzz_case_loader fuzz_point_loader
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for target in case_loader point_loader; do
  kind="${target%_loader}"
  bin="$build/fuzz/fuzz_$target"
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target/"
  log="$build/fuzz_$target.log"
  mkdir -p "$corpus" "$artifacts"
  regressions=(tests/reliability/fuzz_regressions/"$kind"/*)
  if [ -e "${regressions[0]}" ]; then
    "$bin" "${regressions[@]}" >"$build/regressions_$target.log" 2>&1 ||
      { echo "fuzz: $target fails on a regression input (see $build/regressions_$target.log)" >&2; status=1; }
  fi
  if "$bin" -max_total_time="$seconds" -max_len=65536 -timeout=30 -rss_limit_mb=4096 \
       -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" "$build/fuzz/seeds/$target" \
       >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    echo "fuzz: $target: $runs inputs in $seconds s, $cov, corpus $(ls "$corpus" | wc -l) files, 0 findings"
  else
    echo "fuzz: $target: FINDING (input in $artifacts; last lines of $log):" >&2
    tail -40 "$log" >&2
    status=1
  fi
done
exit $status
