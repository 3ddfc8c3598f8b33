#!/usr/bin/env bash
# LIGGGHTS-PUBLIC 3.8.0 reference benchmark for drumix: rotating drum, 8 rpm, one core.
#
# usage: bench/liggghts/run_reference.sh CASE [NTIME]
#   CASE   mono_plain | bi_plain | mono_C | bi_C
#   NTIME  timed rotation steps (default 2000 for mono_*, 1000 for bi_*)
#
# Fills the drum once (cached: skipped when the settled restart file exists), then
# restarts from the settled bed, runs NWARM=200 untimed warm-up steps and NTIME timed
# steps at 8 rpm with plain `liggghts -in` (no mpirun, processor grid 1x1x1).
# stdout gets exactly one line:
#   liggghts CASE particles=N steps=S seconds=T particle_steps_per_s=X [peak_rss_MiB=M
#            cpu_seconds=C particle_steps_per_cpu_s=Y]
# (T = LIGGGHTS "Loop time" of the timed run, wall clock; M = peak RSS of the rotation process;
# C = CPU time of the timed steps: the CPU time of the whole rotation run less that of a second
# run with a single timed step, so reading the restart and the warm-up cancel out. M and C are
# present when /usr/bin/time -v is available.) Progress goes to stderr.
#
# environment:
#   DRUMIX_BENCH_WORK    work root (default <repo>/build/bench-work); the case runs in
#                        $DRUMIX_BENCH_WORK/liggghts/CASE
#   DRUMIX_BENCH_REFILL  1 = redo the fill even if the settled restart exists
#   LIGGGHTS             the LIGGGHTS executable (default: liggghts on PATH)
# exit codes: 0 ok, 1 a LIGGGHTS run failed or its log could not be parsed,
#             2 bad usage, 3 a prerequisite (liggghts, python3) is missing
set -euo pipefail

readonly NWARM=200
readonly RPM=8
# Materials, counts and time steps of the reference case (see README.md and decks/params.py)
readonly R1=0.005 N1=3457           # type 1: 10 mm glass beads, loaded at x < 0

usage() {
    echo "usage: $0 CASE [NTIME]   (CASE: mono_plain | bi_plain | mono_C | bi_C)" >&2
    exit 2
}
log() { echo "run_reference: $*" >&2; }
die() {
    local code=$1
    shift
    echo "run_reference: error: $*" >&2
    exit "$code"
}

[[ $# -ge 1 && $# -le 2 ]] || usage
CASE=$1
case "$CASE" in
    mono_plain | mono_C)
        R2=0.005 N2=3457 DT=8.8369e-05 DEFAULT_NTIME=2000 ;;   # type 2: 10 mm
    bi_plain | bi_C)
        R2=0.0025 N2=27660 DT=4.4185e-05 DEFAULT_NTIME=1000 ;; # type 2: 5 mm
    *) usage ;;
esac
GEOM=${CASE#*_}   # plain | C
NTIME=${2:-$DEFAULT_NTIME}
[[ $NTIME =~ ^[1-9][0-9]*$ ]] || die 2 "NTIME must be a positive integer, got '$NTIME'"

LIGGGHTS_BIN=${LIGGGHTS:-liggghts}
if ! command -v "$LIGGGHTS_BIN" >/dev/null 2>&1; then
    die 3 "'$LIGGGHTS_BIN' not found on PATH. Install LIGGGHTS-PUBLIC 3.8.0, e.g. on Debian 12:
    sudo apt-get install -y liggghts
(or set LIGGGHTS=/path/to/liggghts)."
fi
command -v python3 >/dev/null 2>&1 || die 3 "python3 not found (needed by decks/make_geometry.py)"

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
DECKS=$HERE/decks
WORK_ROOT=${DRUMIX_BENCH_WORK:-$REPO/build/bench-work}
WD=$WORK_ROOT/liggghts/$CASE
mkdir -p "$WD"
WD=$(cd "$WD" && pwd)

# one core: no MPI launcher, and no threading in case a library would use OpenMP
export OMP_NUM_THREADS=1

HAVE_TIME=0
[[ -x /usr/bin/time ]] && HAVE_TIME=1

# run_liggghts TIMEFILE ARGS... : runs LIGGGHTS in $WD, stdout/stderr to out.*, GNU time to TIMEFILE
run_liggghts() {
    local timefile=$1
    shift
    if [[ $HAVE_TIME == 1 ]]; then
        /usr/bin/time -v -o "$timefile" "$LIGGGHTS_BIN" "$@"
    else
        "$LIGGGHTS_BIN" "$@"
    fi
}

# the decks are the reference inputs: copy them fresh into the work dir every time
cp "$DECKS"/*.in "$DECKS"/in.* "$DECKS"/make_geometry.py "$WD"/
cd "$WD"
# meshes from the study's drum file + paddle exclusion regions (1 mm margin slabs)
cp "$REPO/jobs/drums/C.json" drum_C.json
python3 make_geometry.py 0.001 drum_C.json >/dev/null

# inputs that determine the settled bed; recorded so a stale cache can be noticed
fill_stamp() {
    sha256sum in.fill common_materials.in "geom_${GEOM}_fill.in" "geom_${GEOM}_nosplit.in" \
        make_geometry.py drum_C.json | awk '{print $1}'
    echo "r1=$R1 r2=$R2 n1=$N1 n2=$N2 dt=$DT"
}

RESTART=settled_${CASE}.restart
if [[ -s $RESTART && ${DRUMIX_BENCH_REFILL:-0} != 1 ]]; then
    if [[ -f fill.stamp ]] && ! cmp -s fill.stamp <(fill_stamp); then
        log "warning: $WD/$RESTART was made from different decks; rerun with DRUMIX_BENCH_REFILL=1 to refill"
    fi
    log "using cached fill $WD/$RESTART"
else
    log "filling $CASE ($N1 + $N2 beads, 1 s fill + 1 s settle) in $WD; mono takes ~1-2 min, bi ~12 min"
    tmp=${CASE}_inprogress
    rm -f "settled_${tmp}.restart" "settled_${tmp}.dump"
    start=$(date +%s)
    if ! run_liggghts "time.fill_${CASE}" -in in.fill -log "log.fill_${CASE}" -var geom "$GEOM" \
        -var r1 "$R1" -var r2 "$R2" -var n1 "$N1" -var n2 "$N2" -var dt "$DT" -var tag "$tmp" \
        >"out.fill_${CASE}" 2>&1; then
        die 1 "fill failed; see $WD/log.fill_${CASE} and $WD/out.fill_${CASE}"
    fi
    [[ -s settled_${tmp}.restart ]] || die 1 "fill wrote no restart file; see $WD/log.fill_${CASE}"
    nins=$(awk '/^Loop time of/ {n = $12} END {print n}' "log.fill_${CASE}")
    [[ $nins == "$((N1 + N2))" ]] || log "warning: the fill ended with ${nins:-?} beads, expected $((N1 + N2))"
    mv "settled_${tmp}.dump" "settled_${CASE}.dump"
    mv "settled_${tmp}.restart" "$RESTART"   # last: the restart exists only after a complete fill
    fill_stamp >fill.stamp
    log "fill done in $(($(date +%s) - start)) s -> $WD/$RESTART"
fi

TAG=${CASE}_n${NTIME}_$(date +%Y%m%dT%H%M%S)
log "load average before: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
log "rotating $CASE at $RPM rpm: $NWARM warm-up + $NTIME timed steps (dt=$DT s), log $WD/log.rot_$TAG"
if ! run_liggghts "time.rot_$TAG" -in in.rotate -log "log.rot_$TAG" -var geom "$GEOM" -var dt "$DT" \
    -var restart "$RESTART" -var nwarm "$NWARM" -var ntime "$NTIME" -var rpm "$RPM" \
    -var dumpevery 0 -var tag "$TAG" -var rf none >"out.rot_$TAG" 2>&1; then
    die 1 "rotation run failed; see $WD/log.rot_$TAG and $WD/out.rot_$TAG"
fi
log "load average after: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
rm -f "rot_${TAG}.restart"   # end state written by in.rotate; not needed for the benchmark

# "Loop time of T on P procs for S steps with N atoms": the last one is the timed run
loops=$(grep -c '^Loop time of' "log.rot_$TAG" || true)
[[ $loops -ge 2 ]] || die 1 "expected warm-up and timed 'Loop time' lines in $WD/log.rot_$TAG, found $loops"
read -r SEC PROCS STEPS NP < <(grep '^Loop time of' "log.rot_$TAG" | tail -n 1 | awk '{print $4, $6, $9, $12}')
[[ $PROCS == 1 ]] || die 1 "timed run used $PROCS procs, expected 1"
[[ $STEPS == "$NTIME" ]] || die 1 "timed run has $STEPS steps, expected $NTIME"
[[ $NP == "$((N1 + N2))" ]] || log "warning: $NP particles in the timed run, expected $((N1 + N2))"

line=$(awk -v c="$CASE" -v n="$NP" -v s="$STEPS" -v t="$SEC" \
    'BEGIN {printf "liggghts %s particles=%d steps=%d seconds=%s particle_steps_per_s=%.4e", c, n, s, t, n * s / t}')
if [[ $HAVE_TIME == 1 ]]; then
    kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "time.rot_$TAG")
    [[ -n $kb ]] && line+=$(awk -v k="$kb" 'BEGIN {printf " peak_rss_MiB=%.1f", k / 1024}')
    # CPU time of the timed steps: on a loaded machine the wall clock also counts the time other
    # processes had the core. The same run with one timed step gives the CPU time of everything
    # else (start, restart, warm-up).
    cpu_of() { awk -F': ' '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$1"; }
    BASE=${CASE}_n1_$(date +%Y%m%dT%H%M%S)
    if run_liggghts "time.rot_$BASE" -in in.rotate -log "log.rot_$BASE" -var geom "$GEOM" \
        -var dt "$DT" -var restart "$RESTART" -var nwarm "$NWARM" -var ntime 1 -var rpm "$RPM" \
        -var dumpevery 0 -var tag "$BASE" -var rf none >"out.rot_$BASE" 2>&1; then
        rm -f "rot_${BASE}.restart"
        line+=$(awk -v a="$(cpu_of "time.rot_$TAG")" -v b="$(cpu_of "time.rot_$BASE")" \
            -v n="$NP" -v s="$STEPS" \
            'BEGIN {c = a - b; if (c > 0) printf " cpu_seconds=%.2f particle_steps_per_cpu_s=%.4e", c, n * (s - 1) / c}')
    else
        log "warning: the one-step run for the CPU time failed; see $WD/log.rot_$BASE"
    fi
fi
echo "$line" | tee -a results.txt
