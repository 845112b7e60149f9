#!/usr/bin/env bash
# The unit and end-to-end tests built with AddressSanitizer and UndefinedBehaviorSanitizer
# (-fsanitize=address,undefined, no recover) into build-asan/. CI's second step (.ci/run).
#   scripts/sanitize-test.sh [ctest args]
# Any sanitizer report fails it, including one from a tumblerig process a test started and whose
# exit code the test expected to be non-zero: every report is also written to
# build-asan/sanitizer-logs/, which must be empty at the end. Label mc (a 400-run Monte Carlo of
# statistics) stays out, and so do the screening-power bars (populations of hundreds of runs: statistics too); kernel tests need qemu.
cd "$(dirname "$0")/.."
TR_SCRIPT=sanitize-test
source scripts/lib/common.sh

tr_ensure_pkgs g++ cmake make pkg-config libeigen3-dev nlohmann-json3-dev libspdlog-dev libcli11-dev libgpiod-dev \
  libsoci-dev libboost-dev libsqlite3-dev sqlite3 libcpp-httplib-dev git libgtest-dev libgmock-dev python3-jsonschema
build=build-asan
tr_hint "CMake could not configure the sanitizer build: see its message above"
# -O1: a third less build time than -O2 on 2 cores, and ASan's reports as precise.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DTUMBLERIG_SANITIZE=address,undefined -DTUMBLERIG_BUILD_TESTS=ON >/dev/null
tr_hint "the sanitizer build failed: see the compiler's message above"
t0=$(tr_now)
# Only what labels unit and e2e run (the kernel guest, tools and the mc binary are not needed).
cmake --build "$build" -j2 --target tumblerig tumblerig_gen test_hal test_sim test_rig test_sensors test_config \
  test_sequencer test_e2e
echo "sanitize-test: build: $(tr_elapsed "$t0") s" >&2

logs=$PWD/$build/sanitizer-logs
rm -rf "$logs" && mkdir -p "$logs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:exitcode=86:log_path=$logs/asan:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=86:log_path=$logs/ubsan"
tr_hint "a test failed under the sanitizers: ctest's summary above names it; reports are in $logs"
ctest --test-dir "$build" -L 'unit|e2e' -LE mc -E '^screening_power_' --output-on-failure --no-tests=error -j2 "$@"
if compgen -G "$logs/*" >/dev/null; then
  for f in "$logs"/*; do echo "== $f"; head -60 "$f"; done >&2
  tr_die "sanitizer reports above ($(ls "$logs" | wc -l) file(s) in $logs)" \
    "each names the source line; fix the bug, and add its input as a regression test"
fi
echo "sanitize-test: no sanitizer report" >&2
