#!/usr/bin/env bash
# The Debian package on a fresh Debian 12: builds tumblerig_*.deb from BUILD_DIR (cpack), installs
# it into a new minbase chroot with `apt-get install ./tumblerig_*.deb` (dependencies from Debian's
# mirror, as on a station), then, from a folder that is not a source tree, runs the default
# screening on the built-in simulated rig and checks the verdict: exit 0 and report.json PASS, with
# the commit of this build. Also checks the installed layout (schemas, examples, udev rule) and
# that postinst created groups gpio and i2c. Prints the .deb's size and apt's install time.
#   tests/package/install-test.sh [BUILD_DIR]      as root; BUILD_DIR default build (configured)
# The chroot comes from scripts/lib/chroot.sh (cached minbase tarball and .debs); it is deleted
# afterwards.
cd "$(dirname "$0")/../.."
TR_SCRIPT=package-test
source scripts/lib/common.sh
build=$(realpath "${1:-build}")
[[ $(id -u) -eq 0 ]] || tr_die "must run as root (chroot and mounts)" "sudo bash tests/package/install-test.sh $build"
[[ -f $build/CPackConfig.cmake ]] || tr_die "$build is not a configured build folder" \
  "cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo"
tr_ensure_pkgs dpkg-dev jq  # dpkg-shlibdeps for the Depends; jq to read the report

tr_hint "building tumblerig failed: see the compiler's message above"
cmake --build "$build" -j2 --target tumblerig
tr_hint "cpack failed: see its message above (dpkg-shlibdeps needs dpkg-dev)"
rm -rf "$build/deb" && mkdir -p "$build/deb"
(cd "$build" && cpack -G DEB -B "$build/deb" >"$build/deb/cpack.log")
debs=("$build"/deb/tumblerig_*.deb)
[[ ${#debs[@]} -eq 1 && -f ${debs[0]} ]] || tr_die "cpack made no single tumblerig_*.deb in $build/deb" "see $build/deb/cpack.log"
deb=${debs[0]}
size=$(stat -c %s "$deb")
echo "package-test: $(basename "$deb"): $((size / 1024)) KiB; Depends: $(dpkg-deb -f "$deb" Depends)"

source scripts/lib/chroot.sh
tr_chroot_new
root=$TR_ROOT
cp "$deb" "$root/root/"

in_chroot() { tr_in_chroot "$1"; }

tr_hint "apt-get update in the chroot failed: Debian's mirror must be reachable"
t0=$(tr_now)
in_chroot 'apt-get update -qq'
t_update=$(tr_elapsed "$t0")
tr_hint "installing the package failed: see apt's message above (a Depends that Debian 12 cannot satisfy?)"
t0=$(tr_now)
in_chroot "cd /root && apt-get install -y -q ./$(basename "$deb") >/root/apt-install.log"
t_install=$(tr_elapsed "$t0")
set_up=$(sed -n 's/^Setting up \([^ :]*\).*/\1/p' "$root/root/apt-install.log" | tr '\n' ' ')
echo "package-test: apt-get install ./$(basename "$deb"): $t_install s (apt-get update before it: $t_update s);" \
     "set up: $set_up"

tr_hint "the installed layout is not as packaging/CMakeLists.txt says"
for f in /usr/bin/tumblerig /usr/share/tumblerig/schemas/report.schema.json \
         /usr/share/tumblerig/examples/recipes/eol_8dut.json /usr/share/tumblerig/examples/rigs/station_rpi.json \
         /usr/lib/udev/rules.d/60-tumblerig.rules; do
  [[ -f $root$f ]] || tr_die "$f is not installed" "dpkg -c $deb"
done
# Each example's "$schema" must lead to an installed schema (an editor follows it).
for f in "$root"/usr/share/tumblerig/examples/*/*.json; do
  ref=$(jq -r '."$schema"' "$f")
  [[ -f $(dirname "$f")/$ref ]] || tr_die "${f#"$root"}: \$schema $ref leads to no installed schema" "see packaging/CMakeLists.txt"
done
for g in gpio i2c; do
  in_chroot "getent group $g >/dev/null" || tr_die "postinst did not create group $g" "see packaging/postinst"
done

tr_hint "the installed tumblerig failed: see its output above"
version=$(in_chroot 'tumblerig --version')
echo "package-test: $version"
# /root/station: a folder of its own, and no source tree exists in the chroot at all.
rc=0
in_chroot 'mkdir -p /root/station && cd /root/station &&
           tumblerig run -q --no-serials /usr/share/tumblerig/examples/recipes/eol_8dut.json --out run' || rc=$?
((rc == 0)) || tr_die "tumblerig run exited $rc, expected 0 (every DUT PASS)"
report=$root/root/station/run/report.json
outcome=$(jq -r .outcome "$report")
[[ $outcome == PASS ]] || tr_die "report.json outcome is $outcome, expected PASS" "$report"
commit=$(jq -r .tool.commit "$report")
[[ $version == *"(commit $commit)" ]] || tr_die "report.json tool.commit '$commit' is not what --version says: $version"
echo "package-test: PASS: tumblerig run from the .deb: exit 0, report.json outcome $outcome," \
     "$(jq '.devices | length' "$report") DUTs, tool.commit $commit"
