#!/usr/bin/env bash
# The suite for the station's board without the board: cross-builds tumblerig and the unit tests
# for Debian armhf or arm64 with Debian's cross compiler (cmake/toolchains/ARCH.cmake) and runs
# them under qemu-user-static. armhf is the one that matters most: long and size_t are 32 bits
# there, and tests/sequencer/test_int_widths.cpp fails to compile if a time or step count narrowed.
#   scripts/cross-test.sh armhf|arm64 [ctest args]     as root or with sudo; build folder build-ARCH
# It adds the architecture to dpkg (dpkg --add-architecture) and installs the cross compiler,
# qemu-user-static and the :ARCH -dev packages, after checking with apt-get -s that this removes
# no installed package or changes a version. Runs labels unit and e2e under qemu-user (the tests
# that start the tumblerig binary as a process get qemu as its launcher: no binfmt_misc needed),
# except Golden.*
# (amd64's recorded reports to the last digit: armhf's libm and floating-point contraction move the
# fit's results by ~1e-12 and can change its iteration count; the capture itself is identical) and
# label kernel (it needs the board's kernel).
cd "$(dirname "$0")/.."
TR_SCRIPT=cross-test
source scripts/lib/common.sh
arch=${1:-}
case $arch in
  armhf) triplet=arm-linux-gnueabihf qemu=qemu-arm-static ;;
  arm64) triplet=aarch64-linux-gnu qemu=qemu-aarch64-static ;;
  *) tr_die "unknown architecture '${arch}'" "usage: scripts/cross-test.sh armhf|arm64 [ctest args]" ;;
esac
shift

# Eigen, nlohmann-json and CLI11 are headers in /usr/share (architecture all): the host's serve.
# Boost's headers (for SOCI's) are the same on every architecture: the host's serve too.
host_pkgs=(g++-$triplet qemu-user-static cmake make pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev libboost-dev sqlite3)
target_pkgs=(libspdlog-dev:$arch libfmt-dev:$arch libgpiod-dev:$arch libgtest-dev:$arch libgmock-dev:$arch
             libsoci-dev:$arch libsqlite3-dev:$arch libcpp-httplib-dev:$arch)
tr_need dpkg apt-get "this needs Debian's dpkg and apt (Debian 12)"
if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
  echo "cross-test: dpkg --add-architecture $arch" >&2
  "${TR_SUDO[@]}" dpkg --add-architecture "$arch"
  TR_APT_UPDATED=0 && tr_apt_update_once
fi
tr_missing_pkgs "${host_pkgs[@]}" "${target_pkgs[@]}"
if ((${#TR_MISSING[@]} > 0)); then
  # Multiarch needs a library at the same version on both architectures: left alone, apt would
  # take the newest :ARCH one (a security update) and upgrade the host's libc6 and friends under
  # a build machine shared with others. Pin each such :ARCH package to the host's version (an
  # apt-get -s round per pin), and refuse if the host would still lose or change a package.
  tr_apt_update_once
  pins=()
  for ((round = 0; round < 8; round++)); do
    tr_hint "apt-get -s install failed: see apt's message above"
    sim=$(DEBIAN_FRONTEND=noninteractive apt-get install -s --no-install-recommends "${TR_MISSING[@]}" "${pins[@]}")
    # "Inst NAME [installed] (candidate ...)" without ":arch" is an upgrade of a host package.
    upgrades=$(awk '/^Inst / && $2 !~ /:/ && $3 ~ /^\[/ {print $2, substr($3, 2, length($3) - 2)}' <<<"$sim")
    pinned=0
    while read -r pkg old; do
      [[ -n $pkg ]] && grep -q "^Inst $pkg:$arch " <<<"$sim" || continue
      pins+=("$pkg:$arch=$old") pinned=1
    done <<<"$upgrades"
    ((pinned)) || break
  done
  changed=$(grep -E '^Remv ' <<<"$sim" || true)$upgrades
  [[ -z $changed ]] || tr_die "installing the $arch packages would change this machine's own: ${changed//$'\n'/; }" \
    "upgrade the host first (apt-get upgrade), when nobody else is building"
  ((${#pins[@]} == 0)) || echo "cross-test: at the host's versions: ${pins[*]}" >&2
  target_pkgs+=("${pins[@]}")
fi
tr_ensure_pkgs "${host_pkgs[@]}" "${target_pkgs[@]}"

build=build-$arch
tr_hint "CMake could not configure the $arch build: a missing :$arch -dev package? see cmake/toolchains/$arch.cmake"
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchains/$arch.cmake" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
tr_hint "the $arch build failed: see the compiler's message above (test_int_widths: a time or step count is not 64 bits)"
t0=$(tr_now)
cmake --build "$build" -j2 --target tumblerig tumblerig_gen test_hal test_sim test_rig test_sensors test_config test_sequencer test_e2e tumblerig_screening_power
echo "cross-test: $arch build: $(tr_elapsed "$t0") s; $(file -b "$build/app/tumblerig" 2>/dev/null | cut -d, -f1-2 || true)" >&2
tr_hint "a unit test failed under $qemu: ctest's summary above names it"
# screening_power_fast (the fast recipe's population bar, ≈ 40 s natively, several minutes under
# qemu) stays out: screening_power_bar already puts a population through the armhf arithmetic.
# Label mc (the 400-run uncertainty Monte Carlo, ≈ 80 s natively) stays out: it checks statistics,
# not the target's arithmetic, which the rest covers, and under qemu it would take most of CI's time.
ctest --test-dir "$build" -L 'unit|e2e' -LE mc -E '^(Golden\.|screening_power_fast$)' --output-on-failure --no-tests=error -j2 "$@"
