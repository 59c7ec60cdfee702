#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) into BUILD_DIR
# (default: build-fuzz/) and runs each for SECONDS (default 60), one after
# the other, from the seed corpus in data/ (URDFs for fuzz_urdf, scenarios
# for fuzz_scenario). The growing corpus is kept in BUILD_DIR/corpus/<target>;
# crashing inputs are written to BUILD_DIR/findings/. Each finding, once
# fixed, goes to tests/data/fuzz_regressions/<target>-<name> (see
# docs/reliability.md "Fuzzing"). Exits 1 if a target found a crash.
#   tools/run_fuzzers.sh [SECONDS] [TARGET...]     TARGET: urdf, scenario
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-fuzz}"
seconds="${1:-60}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(urdf scenario)
bash "$root/tools/install_dependencies.sh" fuzz
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DRCMIK_BUILD_FUZZERS=ON -DRCMIK_BUILD_TESTS=OFF -DRCMIK_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}" >/dev/null
status=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  mkdir -p "$corpus" "$findings"
  case "$target" in
    urdf) seeds="$root/data/urdf" ;;
    scenario) seeds="$root/data/scenarios" ;;
    *) echo "rcmik: unknown fuzz target '$target' (urdf, scenario)" >&2; exit 2 ;;
  esac
  echo "rcmik: fuzz_$target for $seconds s" >&2
  # -timeout: an input that runs longer than 10 s is a hang (a finding).
  # fuzz/lsan.supp: urdfdom's own leak on trees it rejects (docs/reliability.md).
  LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp:print_suppressions=0" "$build/bin/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$seeds" \
    2>"$build/fuzz_$target.log" || status=1
  grep -E "^stat::|^#[0-9]+ +DONE" "$build/fuzz_$target.log" >&2 || true
done
exit "$status"
