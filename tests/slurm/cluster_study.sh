# Sourced by the tests of this folder, with `name` set: a throwaway single-node Slurm
# (scripts/slurm/local-cluster.sh) and a two-job study of ~850 beads each, 3 s of rotation sampled
# every 0.25 s, in $work/$name (to run on Slurm) and $work/reference (an uninterrupted local run).
# Defines fail(); exits 77 (skipped) when not root, since the cluster's daemons need it.
# Arguments of the sourcing script: DRUMIX_BINARY SOURCE_DIR.
set -euo pipefail
drumix=$(realpath "$1") source_dir=$(realpath "$2")

fail() { echo "FAIL: $*" >&2; exit 1; }
[[ $(id -u) == 0 ]] || { echo "SKIP: a local Slurm cluster needs root"; exit 77; }
command -v sbatch >/dev/null || fail "sbatch not found: scripts/setup.sh installs slurm-wlm and munge"
command -v sqlite3 >/dev/null || fail "sqlite3 not found: scripts/setup.sh installs it"

work=$(mktemp -d "/tmp/drumix-$name-test.XXXXXX")
cluster=$work/cluster
cleanup() {
  "$source_dir/scripts/slurm/local-cluster.sh" down "$cluster" >/dev/null 2>&1 || true
  if [[ ${keep:-0} == 1 ]]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
keep=1  # until the end: on a failure the logs stay for a look

"$source_dir/scripts/slurm/local-cluster.sh" up "$cluster"
export SLURM_CONF=$cluster/etc/slurm.conf
# The study file is written outside jobs/: its drum's materials come from the shipped library.
export DRUMIX_LIBRARY_PATH=$source_dir/jobs

mkdir -p "$work/$name" "$work/reference"
cat >"$work/study.json" <<JSON
{
  "kind": "study", "name": "$name",
  "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
               "bed": {"diameters": [0.006, 0.006]},
               "protocol": {"fill_time": 0.5, "settle_time": 0.5},
               "rotation": {"rpm": 10, "duration": 3}, "sampling": {"every": 0.25},
               "snapshots": {"every": 0}},
  "design": [{"factors": {"rotation.rpm": [10, 20]}}]
}
JSON
cp "$work/study.json" "$work/$name/study.json"
cp "$work/study.json" "$work/reference/study.json"
