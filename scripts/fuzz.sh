#!/usr/bin/env bash
# libFuzzer on the three readers of untrusted input (tests/fuzz): recipe, rig config, capture (with
# the analysis behind it). Builds them with clang (-fsanitize=fuzzer,address,undefined) into
# build-fuzz/ and runs each for a fixed time from its committed seed corpus (tests/fuzz/corpus/,
# copied: the committed corpus is not changed by a run).
#   scripts/fuzz.sh [SECONDS]     each target for SECONDS (default 30; CI's short run)
#   scripts/fuzz.sh --runs N      each target for N executions (the README's long run: 1000000)
# Prints each target's executions; fails on the first crash, leak, timeout or sanitizer report,
# with the input saved under build-fuzz/artifacts/ (make it a regression input in the corpus and
# a test). The README's "Fuzzing" section has the figures of a long run.
cd "$(dirname "$0")/.."
TR_SCRIPT=fuzz
source scripts/lib/common.sh

seconds=30 runs=
if [[ ${1:-} == --runs ]]; then runs=${2:-}; [[ $runs =~ ^[0-9]+$ ]] || tr_die "--runs needs a whole number" "usage: scripts/fuzz.sh [SECONDS | --runs N]"
elif [[ -n ${1:-} ]]; then seconds=$1
fi
[[ $seconds =~ ^[0-9]+$ ]] || tr_die "SECONDS must be a whole number, got '$seconds'" "usage: scripts/fuzz.sh [SECONDS | --runs N]"
if [[ -n $runs ]]; then limit=(-runs="$runs"); else limit=(-max_total_time="$seconds"); fi

# libclang-rt-14-dev: libFuzzer and the sanitizer runtimes (clang alone, without recommends, lacks them)
tr_ensure_pkgs clang libclang-rt-14-dev g++ cmake make pkg-config libeigen3-dev nlohmann-json3-dev libspdlog-dev libcli11-dev libgpiod-dev \
  libsoci-dev libboost-dev libsqlite3-dev libcpp-httplib-dev
tr_hint "CMake could not configure the fuzz build with clang++: see its message above"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DTUMBLERIG_FUZZ=ON \
  -DTUMBLERIG_BUILD_TESTS=OFF >/dev/null
tr_hint "the fuzz targets did not build: see the compiler's message above"
cmake --build build-fuzz -j2 --target fuzz_recipe fuzz_rig_config fuzz_capture

mkdir -p build-fuzz/artifacts
for t in recipe rig_config capture; do
  work=build-fuzz/corpus/$t
  mkdir -p "$work"
  cp -n tests/fuzz/corpus/$t/* "$work"/
  log=build-fuzz/fuzz_$t.log
  tr_hint "fuzz_$t found a crash or sanitizer report: the input is in build-fuzz/artifacts/, the log in $log"
  # -rss_limit_mb: a reader that buffers without bound is a bug here too.
  ASAN_OPTIONS=detect_leaks=1 build-fuzz/tests/fuzz/fuzz_$t "$work" "${limit[@]}" -timeout=10 \
    -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/$t- >"$log" 2>&1 || {
    tail -40 "$log" >&2
    false
  }
  done_runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  took=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*$')
  echo "fuzz: fuzz_$t: $done_runs executions in ${took:-?} s, no crash ($(ls "$work" | wc -l) corpus inputs)"
done
