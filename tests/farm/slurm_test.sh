#!/bin/sh
# The Slurm recipe of docs/cli.md ("Slurm array job"), run for real: a
# one-node cluster on this machine (munged, slurmctld and slurmd on free
# localhost ports, from a slurm.conf in a temporary directory), the
# documented render.sbatch, stitch.sbatch and submit lines taken from the
# document itself, and the stitched showcase.png compared byte for byte with
# one whole render (both with SOURCE_DATE_EPOCH, so their metadata agree). The daemons are stopped on every exit.
#
# Needs slurm-wlm and munge (.ci/run installs them) and root or passwordless
# sudo to start the daemons; without them it says so loudly and exits 77,
# which ctest reports as skipped.
# Usage: tests/farm/slurm_test.sh RAYTRACE_BINARY REPO_DIR
set -eu
raytrace=$(realpath "$1")
repo=$(realpath "$2")
skip=77

loud_skip() {
    echo "=====================================================================" >&2
    echo "SKIPPED: the Slurm recipe was NOT tested: $*" >&2
    echo "=====================================================================" >&2
    exit $skip
}

for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
    command -v "$tool" >/dev/null || PATH=$PATH:/usr/sbin:/sbin
    command -v "$tool" >/dev/null || loud_skip "$tool is not installed (apt-get install slurm-wlm munge)"
done

# Root starts the daemons itself; a sudo user through passwordless sudo.
if [ "$(id -u)" -eq 0 ]; then
    as_root() { "$@"; }
    as_munge() { runuser -u munge -- "$@"; }
elif sudo -n true 2>/dev/null; then
    as_root() { sudo -n "$@"; }
    as_munge() { sudo -n -u munge "$@"; }
else
    loud_skip "starting munged, slurmctld and slurmd needs root or passwordless sudo"
fi
id munge >/dev/null 2>&1 || loud_skip "there is no munge user (the munge package creates it)"

work=$(mktemp -d "${TMPDIR:-/tmp}/raytrace-slurm.XXXXXX")
# munged refuses a directory that a user other than root or munge owns, so
# its own lies in /tmp (root's, sticky), made by root and given to munge.
munge_dir=$(as_root mktemp -d /tmp/raytrace-munge.XXXXXX)
stop_daemons() {
    [ -n "${SLURM_CONF:-}" ] && scancel --user="$(id -un)" 2>/dev/null && sleep 1
    for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$munge_dir/munged.pid"; do
        if [ -s "$pidfile" ]; then
            pid=$(cat "$pidfile")
            as_root kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do as_root kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        fi
    done
    as_root rm -rf "$work" "$munge_dir"
    return 0
}
trap stop_daemons EXIT
trap 'exit 1' HUP INT TERM

free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

daemon_logs() {
    for log in "$munge_dir/munged.log" "$work/slurmctld.log" "$work/slurmd.log"; do
        if as_root test -f "$log"; then
            echo "--- $log"
            as_root tail -n 20 "$log"
        fi
    done >&2
}

# 1. munged with its own key and socket, so a system munged is neither needed nor disturbed.
as_root chmod 755 "$munge_dir"
as_root chown munge:munge "$munge_dir"
as_munge mungekey --create --keyfile="$munge_dir/munge.key" >/dev/null
as_munge munged --socket="$munge_dir/munge.socket" --key-file="$munge_dir/munge.key" \
    --pid-file="$munge_dir/munged.pid" --log-file="$munge_dir/munged.log" --seed-file="$munge_dir/munged.seed" ||
    { daemon_logs; loud_skip "munged did not start"; }

# 2. slurmctld and slurmd, one node with this machine's CPUs, on free ports.
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=raytrace-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_dir/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=kill_invalid_depend
MpiDefault=none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
as_root slurmctld -f "$SLURM_CONF" || { daemon_logs; loud_skip "slurmctld did not start"; }
as_root slurmd -f "$SLURM_CONF" -N localhost || { daemon_logs; loud_skip "slurmd did not start"; }
ready=""
for _ in $(seq 150); do
    if [ "$(sinfo -h -o %T 2>/dev/null)" = "idle" ]; then ready=yes; break; fi
    sleep 0.2
done
[ -n "$ready" ] || { daemon_logs; loud_skip "the node did not come up idle within 30 s"; }
echo "slurm: node localhost idle with $cpus CPUs, slurmctld on port $ctld_port, slurmd on $slurmd_port"

# 3. The three blocks of the document's Slurm section, as written there.
section=$(awk '/^### Slurm array job/ { on = 1; next } on && /^##/ { exit } on' "$repo/docs/cli.md")
block() {
    printf '%s\n' "$section" | awk -v want="$1" '/^```/ { if (inside) { inside = 0; n++ } else inside = 1; next }
                                              inside && n + 1 == want'
}
jobs=$work/jobs
mkdir -p "$jobs"
ln -s "$repo/scenes" "$jobs/scenes"
block 1 >"$jobs/render.sbatch"
block 2 >"$jobs/stitch.sbatch"
grep -q -- '--array=' "$jobs/render.sbatch" && grep -q 'raytrace stitch' "$jobs/stitch.sbatch" ||
    { echo "FAIL: docs/cli.md's Slurm section no longer has render.sbatch and stitch.sbatch blocks" >&2; exit 1; }
# The submit lines, with --wait so that the test can wait, and one CPU per
# task: a small node cannot give the document's eight.
{
    echo 'sbatch() { command sbatch --wait --cpus-per-task=1 "$@"; }'
    block 3
} >"$jobs/submit.sh"
cat "$jobs/submit.sh"
as_root chmod -R a+rX "$work"
(
    cd "$jobs"
    SOURCE_DATE_EPOCH=1700000000 PATH=$(dirname "$raytrace"):$PATH timeout 600 sh -e submit.sh
) || {
    status=$?
    echo "FAIL: the documented jobs failed (exit $status); job output:" >&2
    tail -n 20 "$jobs"/slurm-*.out >&2 || true
    daemon_logs
    exit 1
}

# 4. The stitched image against one whole render, byte for byte.
[ -f "$jobs/showcase.png" ] || { echo "FAIL: stitch.sbatch wrote no showcase.png" >&2; exit 1; }
ls "$jobs/tiles"
# From where the jobs ran, so that the scene is named as in their metadata.
(cd "$jobs" && SOURCE_DATE_EPOCH=1700000000 "$raytrace" render scenes/showcase.json -o "$work/whole.png" --quiet \
    --width 3840 --height 2160)
cmp "$work/whole.png" "$jobs/showcase.png" ||
    { echo "FAIL: the stitched showcase.png is not the whole render's bytes" >&2; exit 1; }
echo "PASS: the documented Slurm array job stitches to the whole render's bytes"
