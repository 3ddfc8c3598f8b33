#!/usr/bin/env bash
# Regenerates the stored beds that tests/mixing/repose_snapshot_test.cpp measures: the study's
# full-size ordinary drum (mono 10 mm beads, 70 %) after 2.5 s and 5 s of rotation at 8 and at
# 40 rpm, from drum-8rpm.json and drum-40rpm.json, each frame a CSV file x,y,z,type,radius (six
# significant digits, as h5dump writes them). The test reads these files as they are; rerunning
# this script only refreshes them (~3 minutes). Usage: make_snapshots.sh [DRUMIX_BINARY]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
drumix=${1:-$here/../../../build/drumix}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for rpm in 8 40; do
  "$drumix" simulate "$here/drum-${rpm}rpm.json" --out "$work/$rpm" > /dev/null
  for step in step_000001 step_000002; do
    for field in positions radius species; do
      h5dump -d "/$step/$field" -y -w 0 -o "$work/$field.txt" "$work/$rpm/snapshots.h5" > /dev/null
    done
    t=$(h5dump -a "/$step/time" "$work/$rpm/snapshots.h5" | sed -n 's/.*(0): //p')
    python3 - "$work" "$here/bed-${rpm}rpm-t${t}.csv" <<'PY'
import sys
work, out = sys.argv[1], sys.argv[2]
def numbers(name):
    return [v for v in open(f"{work}/{name}.txt").read().replace(",", " ").split()]
p, r, s = numbers("positions"), numbers("radius"), numbers("species")
with open(out, "w") as f:
    f.write("x,y,z,type,radius\n")
    for i in range(len(r)):
        f.write(f"{p[3*i]},{p[3*i+1]},{p[3*i+2]},{int(s[i]) + 1},{r[i]}\n")
PY
  done
done
ls -l "$here"/bed-*.csv
