#!/usr/bin/env bash
# Set-up (packages, build of the program only) and the default screening: the 8-DUT end-of-line
# recipe on the built-in simulated rig. Extra arguments go to `tumblerig run` (e.g. --out DIR,
# --rig RIG.json). Without a serial option (--serial, --serials, --no-serials) it adds --no-serials:
# the default screening is a lab run, and this script is called without a terminal (CI, the README).
# Pass --serial SOCKET=SN (or --serials FILE) for a production run with per-DUT records.
cd "$(dirname "$0")/.."
source scripts/lib/common.sh
[[ -x build/app/tumblerig ]] || echo "run.sh: first run: installing packages and building tumblerig (a few minutes)" >&2
bash scripts/setup.sh >/dev/null
trap - ERR   # from here the exit code is tumblerig's verdict (0 PASS, 1 FAIL, 2, 3, 130), not a set-up failure
serial_opt=(--no-serials)
for a in "$@"; do
  case $a in --serial|--serial=*|--serials|--serials=*|--no-serials) serial_opt=() ;; esac
done
exec ./build/app/tumblerig run fixtures/recipes/eol_8dut.json "${serial_opt[@]}" "$@"
