#!/usr/bin/env bash
# drumix against LIGGGHTS-PUBLIC 3.8.0 over the whole drum protocol (fill 1 s, settle 1 s,
# rotation at 8 rpm), one core each, back to back in one run.
#
# usage: bench/drum_protocol_vs_liggghts.sh [CASE ...] [--rotate SECONDS] [--refill[=CASE,...]]
#   CASE       mono_plain (the ordinary drum, 3457 + 3457 beads of 10 mm, dt 8.8369e-5 s) and/or
#              bi_C (configuration C, 3457 x 10 mm + 27660 x 5 mm, dt 4.4185e-5 s);
#              default: both
#   --rotate   simulated seconds of rotation (default 2 for mono_plain, 0.5 for bi_C)
#   --refill   redo LIGGGHTS' fill + settle in this run (all cases, or those listed) even when
#              a cached one exists
#
# For each CASE:
#  1. LIGGGHTS: decks/in.fill (insert/pack behind the splitter plane, 1 s; splitter removed,
#     settle 1 s), then decks/in.rotate from the settled restart (no warm-up: nwarm = 0) for the
#     rotation. The fill is the one bench/liggghts/run_reference.sh caches, in the same work dir
#     ($DRUMIX_BENCH_WORK/liggghts/CASE, default build/bench-work): when settled_CASE.restart
#     exists (and --refill does not name the case) the fill is not rerun, and its timing is
#     taken from the log of the run that made it (log.fill_CASE, time.fill_CASE; that run's date
#     and load average are printed). The bi fill takes 12-15 min on this machine.
#     Configuration C is LIGGGHTS' STL meshes of drum, shaft and the 8 paddles of
#     jobs/drums/C.json (decks/make_geometry.py makes them from that file).
#  2. drumix: build/bench/drum_protocol_bench (job::run_drum_job with job::DrumJobOutput, i.e.
#     exactly `drumix simulate JOB --out DIR`) on the same case: the same counts (bed.counts),
#     time step (time_step.value) and skin (neighbour.skin 0.002), default sampling (every 0.5 s)
#     and snapshots (every 5 s, with pictures; so one at t_rot = 0). Its fill is drumix's own:
#     jittered FCC lattice waves falling behind the splitter; configuration C is drumix's analytic
#     shaft and 4 mm paddles (jobs/drums/C.json), not the meshes.
# Rates are particle-steps per second with the full bead count N: N x steps / wall seconds, over
# the whole protocol and per phase (LIGGGHTS' phases from its "Loop time" lines, its whole
# protocol from the processes' wall time; drumix's per phase from drum_protocol_bench).
# The whole-protocol ratio is also given on CPU time (user + system), steadier than wall time on
# a loaded machine; the load average is printed before each phase.
# Peak RSS: /usr/bin/time -v (LIGGGHTS: the larger of the fill and rotation processes) and
# getrusage (drumix).
# Last lines, one per case:
#   ratio CASE whole_protocol drumix_over_liggghts=R fill=.. settle=.. rotate=..
# exit 0 when every whole-protocol ratio is >= 3, 1 otherwise, 2 usage, 3 missing prerequisite.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
work=${DRUMIX_BENCH_WORK:-$REPO/build/bench-work}
bench=${DRUMIX_PROTOCOL_BENCH:-$REPO/build/bench/drum_protocol_bench}
LIGGGHTS_BIN=${LIGGGHTS:-liggghts}
DECKS=$REPO/bench/liggghts/decks

die() { code=$1; shift; echo "drum_protocol_vs_liggghts: $*" >&2; exit "$code"; }
[[ -x $bench ]] || die 3 "build $bench first (cmake --build BUILD --target drum_protocol_bench)"
command -v "$LIGGGHTS_BIN" >/dev/null || die 3 "'$LIGGGHTS_BIN' not found (apt-get install liggghts)"
command -v python3 >/dev/null || die 3 "python3 not found (decks/make_geometry.py)"
[[ -x /usr/bin/time ]] || die 3 "/usr/bin/time not found (apt-get install time)"

cases=() rotate="" refill=""
while (($#)); do
  case "$1" in
    mono_plain | bi_C) cases+=("$1") ;;
    --rotate) [[ $# -ge 2 ]] || die 2 "--rotate needs SECONDS"; rotate=$2; shift ;;
    --rotate=*) rotate=${1#*=} ;;
    --refill) refill=all ;;
    --refill=*) refill=${1#*=} ;;
    *) die 2 "unknown argument '$1' (cases: mono_plain bi_C)" ;;
  esac
  shift
done
((${#cases[@]})) || cases=(mono_plain bi_C)
[[ -z $rotate || $rotate =~ ^[0-9]*\.?[0-9]+$ ]] || die 2 "--rotate wants seconds, got '$rotate'"
export OMP_NUM_THREADS=1
# The job files are written under $work: their drums and materials come from the shipped library.
export DRUMIX_LIBRARY_PATH=$REPO/jobs
load() { cut -d' ' -f1-3 /proc/loadavg; }
say() { echo "== $*" >&2; }
wall_of() { # elapsed seconds from a /usr/bin/time -v report
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$1"
}
cpu_of() { awk -F': ' '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$1"; }
rss_of() { awk -F': ' '/Maximum resident set size/ {printf "%.1f", $2 / 1024}' "$1"; }
rate() { awk -v n="$1" -v s="$2" -v t="$3" 'BEGIN { printf "%.4e", (t > 0 ? n * s / t : 0) }'; }
div() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<"$2"; }

status=0
summary=()
for case in "${cases[@]}"; do
  case $case in
    mono_plain) geom=plain drum=ordinary disp=mono r2=0.005 n2=3457 dt=8.8369e-05 def_rot=2 ;;
    bi_C) geom=C drum=C disp=bi r2=0.0025 n2=27660 dt=4.4185e-05 def_rot=0.5 ;;
  esac
  r1=0.005 n1=3457
  n=$((n1 + n2))
  rot=${rotate:-$def_rot}
  nfill=$(awk -v d="$dt" 'BEGIN { printf "%d", int(1.0 / d + 0.5) }')
  nrot=$(awk -v d="$dt" -v r="$rot" 'BEGIN { printf "%d", int(r / d + 0.5) }')
  ((nrot > 0)) || die 2 "--rotate $rot is shorter than a time step"
  wd=$work/liggghts/$case
  mkdir -p "$wd"
  say "$case: $n beads, dt $dt s, fill $nfill + settle $nfill + rotation $nrot steps ($rot s at 8 rpm)"

  # ---- LIGGGHTS: fill + settle (the decks' in.fill; cache shared with run_reference.sh) -------
  cp "$DECKS"/*.in "$DECKS"/in.* "$DECKS"/make_geometry.py "$wd"/
  cp "$REPO/jobs/drums/C.json" "$wd/drum_C.json"
  (cd "$wd" && python3 make_geometry.py 0.001 drum_C.json >/dev/null)
  fill_stamp() {
    (cd "$wd" && sha256sum in.fill common_materials.in "geom_${geom}_fill.in" \
      "geom_${geom}_nosplit.in" make_geometry.py drum_C.json | awk '{print $1}')
    echo "r1=$r1 r2=$r2 n1=$n1 n2=$n2 dt=$dt"
  }
  # a fill of this case still running (e.g. started by run_reference.sh): wait for its restart
  while pgrep -f "log.fill_$case( |$)" >/dev/null; do say "waiting for a running LIGGGHTS fill of $case"; sleep 20; done
  if [[ $refill == all || ,$refill, == *,$case,* || ! -s $wd/settled_$case.restart ]]; then
    say "LIGGGHTS $case fill + settle (load $(load)); mono ~1-2 min, bi ~12-15 min"
    tmp=${case}_inprogress
    rm -f "$wd/settled_$tmp.restart" "$wd/settled_$tmp.dump"
    echo "start $(date -Is) load $(load)" >"$wd/fill.load"
    (cd "$wd" && /usr/bin/time -v -o "time.fill_$case" "$LIGGGHTS_BIN" -in in.fill \
      -log "log.fill_$case" -var geom "$geom" -var r1 $r1 -var r2 $r2 -var n1 $n1 -var n2 $n2 \
      -var dt $dt -var tag "$tmp" >"out.fill_$case" 2>&1) || die 1 "LIGGGHTS fill failed, see $wd/log.fill_$case"
    echo "end $(date -Is) load $(load)" >>"$wd/fill.load"
    mv "$wd/settled_$tmp.dump" "$wd/settled_$case.dump"
    mv "$wd/settled_$tmp.restart" "$wd/settled_$case.restart"
    fill_stamp >"$wd/fill.stamp"
    fill_note="timed in this run"
  else
    cmp -s "$wd/fill.stamp" <(fill_stamp) ||
      say "warning: the cached fill in $wd was made from other decks; use --refill"
    fill_note="cached fill, timed $(date -r "$wd/time.fill_$case" -Is)"
    [[ -f $wd/fill.load ]] && fill_note+=" ($(tr '\n' ' ' <"$wd/fill.load"))"
  fi
  # the fill log's two timed runs: fill (with insertion) and settle
  mapfile -t floops < <(awk '/^Loop time of/ {print $4, $9, $12}' "$wd/log.fill_$case")
  ((${#floops[@]} == 2)) || die 1 "expected 2 'Loop time' lines in $wd/log.fill_$case"
  read -r l_fill s_fill n_fill <<<"${floops[0]}"
  read -r l_settle s_settle n_settle <<<"${floops[1]}"
  [[ $n_settle == "$n" ]] || say "warning: LIGGGHTS' fill ended with $n_settle beads, expected $n"
  l_fillwall=$(wall_of "$wd/time.fill_$case")
  l_fillrss=$(rss_of "$wd/time.fill_$case")
  l_fillcpu=$(cpu_of "$wd/time.fill_$case")

  # ---- LIGGGHTS: rotation from the settled bed (in.rotate, no warm-up) ---------------------------
  tag=${case}_protocol_n${nrot}_$(date +%Y%m%dT%H%M%S)
  say "LIGGGHTS $case rotation, $nrot steps (load $(load))"
  (cd "$wd" && /usr/bin/time -v -o "time.rot_$tag" "$LIGGGHTS_BIN" -in in.rotate -log "log.rot_$tag" \
    -var geom "$geom" -var dt $dt -var restart "settled_$case.restart" -var nwarm 0 \
    -var ntime "$nrot" -var rpm 8 -var dumpevery 0 -var tag "$tag" -var rf none \
    >"out.rot_$tag" 2>&1) || die 1 "LIGGGHTS rotation failed, see $wd/log.rot_$tag"
  rm -f "$wd/rot_$tag.restart"
  l_rot=$(awk '/^Loop time of/ {t += $4} END {print t}' "$wd/log.rot_$tag")   # run 0 + run NTIME
  l_rotwall=$(wall_of "$wd/time.rot_$tag")
  l_rotrss=$(rss_of "$wd/time.rot_$tag")
  l_rotcpu=$(cpu_of "$wd/time.rot_$tag")
  l_cpu=$(awk -v a="$l_fillcpu" -v b="$l_rotcpu" 'BEGIN { print a + b }')
  l_builds=$(awk '/^Neighbor list builds/ {b = $5} END {print b}' "$wd/log.rot_$tag")
  l_total=$(awk -v a="$l_fillwall" -v b="$l_rotwall" 'BEGIN { print a + b }')
  l_steps=$((s_fill + s_settle + nrot))
  l_rss=$(awk -v a="$l_fillrss" -v b="$l_rotrss" 'BEGIN { print (a > b ? a : b) }')
  lig="liggghts $case particles=$n steps=$l_steps fill_s=$l_fill settle_s=$l_settle rotate_s=$l_rot"
  lig+=" total_s=$l_total cpu_s=$l_cpu (wall: fill+settle process $l_fillwall s, rotation process $l_rotwall s)"
  lig+=" rotation_neighbour_builds=$l_builds peak_rss_MiB=$l_rss particle_steps_per_s=$(rate $n $l_steps $l_total)"
  echo "$lig"
  echo "liggghts $case per-phase particle_steps_per_s: fill=$(rate $n "$s_fill" "$l_fill")" \
    "settle=$(rate $n "$s_settle" "$l_settle") rotate=$(rate $n $nrot "$l_rot"); fill: $fill_note"

  # ---- drumix: the whole protocol in one process --------------------------------------------------
  dwd=$work/drumix/$case
  rm -rf "$dwd/out"
  mkdir -p "$dwd"
  # the default cadence (samples every 0.5 s of rotation); a shorter rotation samples at its end
  sampling=$(awk -v r="$rot" 'BEGIN { if (r < 0.5) printf ", \"sampling\": {\"every\": %s}", r }')
  cat >"$dwd/job.json" <<EOF
{"kind": "drum", "name": "protocol_$case", "drum": "$drum",
 "bed": {"dispersity": "$disp", "counts": [$n1, $n2]},
 "rotation": {"rpm": 8, "duration": $rot},
 "time_step": {"value": $dt}, "neighbour": {"skin": 0.002}$sampling}
EOF
  say "drumix $case whole protocol (load $(load))"
  ours=$("$bench" "$dwd/job.json" --out "$dwd/out" --label "$case")
  say "drumix $case done (load $(load))"
  echo "$ours"
  d_total=$(field total_s "$ours") d_steps=$(field steps "$ours") d_cpu=$(field cpu_s "$ours")
  d_fill=$(field fill_s "$ours") d_settle=$(field settle_s "$ours") d_rot=$(field rotate_s "$ours")
  d_step=$(field step_s "$ours") d_idx=$(field indices_s "$ours") d_snap=$(field snapshots_s "$ours")
  echo "drumix $case per-phase particle_steps_per_s: fill=$(rate $n "$s_fill" "$d_fill")" \
    "settle=$(rate $n "$s_settle" "$d_settle") rotate=$(rate $n $nrot "$d_rot");" \
    "indices+snapshots $(awk -v i="$d_idx" -v s="$d_snap" -v t="$d_step" 'BEGIN { printf "%.2f %%", 100 * (i + s) / t }') of the stepping"

  ratio=$(awk -v l="$l_total" -v d="$d_total" -v ls="$l_steps" -v ds="$d_steps" \
    'BEGIN { printf "%.2f", (ds / d) / (ls / l) }')
  cratio=$(awk -v l="$l_cpu" -v d="$d_cpu" -v ls="$l_steps" -v ds="$d_steps" \
    'BEGIN { printf "%.2f", (ds / d) / (ls / l) }')
  line="ratio $case whole_protocol drumix_over_liggghts=$ratio (cpu time: $cratio) fill=$(div "$l_fill" "$d_fill")"
  line+=" settle=$(div "$l_settle" "$d_settle") rotate=$(div "$l_rot" "$d_rot")"
  # rotation on CPU time: LIGGGHTS' rotation process; drumix's rotate_s scaled by its CPU share
  line+=" rotate_cpu=$(awk -v l="$l_rotcpu" -v r="$d_rot" -v c="$d_cpu" -v t="$d_total" \
    'BEGIN { printf "%.2f", l / (r * c / t) }')"
  line+=" peak_rss_MiB liggghts=$l_rss drumix=$(field peak_rss_MiB "$ours")"
  summary+=("$line")
  awk -v r="$ratio" 'BEGIN { exit !(r >= 3) }' || status=1
done
printf '%s\n' "${summary[@]}"
exit $status
