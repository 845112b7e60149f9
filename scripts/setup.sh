#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages only) and builds tumblerig into build/.
#   setup.sh           the packages and the one target the screening needs (build/app/tumblerig)
#   setup.sh --tests   also the test packages and every test binary
# Safe to run again: apt is asked only for packages that are not installed yet, and the build is
# incremental. On failure it says which command failed and what to check.
cd "$(dirname "$0")/.."
source scripts/lib/common.sh

with_tests=0
case ${1:-} in
  --tests) with_tests=1 ;;
  "") ;;
  *) tr_die "unknown argument '$1'" "usage: scripts/setup.sh [--tests]" ;;
esac

# libcpp-httplib-dev: the operator panel's web server (tumblerig serve).
# libsoci-dev: the results store (SQLite and PostgreSQL backends); its headers include Boost's
# (Debian's package does not depend on libboost-dev) and <sqlite3.h>.
build_packages=(g++ cmake make pkg-config libeigen3-dev nlohmann-json3-dev libspdlog-dev libcli11-dev
                libgpiod-dev libcpp-httplib-dev git libsoci-dev libboost-dev libsqlite3-dev)
# postgresql: the throwaway cluster of the store tests and benchmark (tests/pg/pg_cluster.sh); sqlite3 and
# psql (postgresql-client, with postgresql): independent SQL clients the store tests check against.
test_packages=(libgtest-dev libgmock-dev python3-jsonschema postgresql sqlite3
                chromium chromium-driver python3-selenium)  # the browser tests (label browser)

packages=("${build_packages[@]}")
((with_tests)) && packages+=("${test_packages[@]}")
tr_ensure_pkgs "${packages[@]}"

# A build folder configured with tests keeps them (the main job only builds less); a new one gets
# them only when asked, so the first screening does not wait for GoogleTest binaries.
cache=build/CMakeCache.txt
tests_opt=()
if ((with_tests)); then tests_opt=(-DTUMBLERIG_BUILD_TESTS=ON)
elif [[ ! -f $cache ]]; then tests_opt=(-DTUMBLERIG_BUILD_TESTS=OFF)
fi
tr_hint "CMake could not configure the project: see its message above (a missing -dev package?)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "${tests_opt[@]}" >/dev/null
tr_hint "the build failed: see the compiler's message above"
if ((with_tests)); then
  cmake --build build -j2
else
  cmake --build build -j2 --target tumblerig
fi
