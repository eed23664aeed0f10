#!/usr/bin/env bash
# `make fuzz FUZZ_SECONDS=N`: installs clang and libFuzzer if missing, builds the fuzz targets
# (tests/fuzz/CMakeLists.txt) into FUZZ_DIR and runs each target for N seconds on a copy of the
# seed corpus tests/fuzz/corpus/linear. A finding stops the run with a non-zero exit and leaves
# the input in FUZZ_DIR/artifacts/ (turn it into a test in tests/robustness/).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
fuzz_dir="${FUZZ_DIR:-build-fuzz}"
targets="${FUZZ_TARGETS:-linear_problem_fuzzer solve_fuzzer}"
jobs="${JOBS:-2}"

need=()
command -v clang++ >/dev/null || need+=(clang)
dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed" ||
  need+=(libclang-rt-14-dev)
if [ ${#need[@]} -gt 0 ]; then
  echo "fuzz: installing ${need[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

cmake -S tests/fuzz -B "$fuzz_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$fuzz_dir" -j "$jobs"

mkdir -p "$fuzz_dir/artifacts"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for target in $targets; do
  corpus="$fuzz_dir/corpus/$target"
  mkdir -p "$corpus"
  cp -n tests/fuzz/corpus/linear/* "$corpus/" 2>/dev/null || true
  echo "fuzz: $target for ${seconds}s"
  "$fuzz_dir/$target" "$corpus" -dict=tests/fuzz/linear.dict -max_total_time="$seconds" \
    -max_len=4096 -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$fuzz_dir/artifacts/$target-" 2>&1 | tee "$fuzz_dir/$target.log" |
    grep -E "^#[0-9]+ *(INITED|DONE|pulse)|stat::|ERROR|invariant|SUMMARY|Test unit" || true
  if grep -qE "ERROR: |fuzz invariant broken|Test unit written" "$fuzz_dir/$target.log"; then
    echo "fuzz: $target found a problem; see $fuzz_dir/$target.log and $fuzz_dir/artifacts/" >&2
    exit 1
  fi
done
echo "fuzz: no findings"
