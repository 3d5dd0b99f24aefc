#!/usr/bin/env bash
# A real single-node SLURM for the suite's cluster tests (tests/test_slurm.py), and for
# rehearsing a study's submission on one machine (docs/parallel.md):
#
#   bash .ci/slurm.sh start    install (Debian's slurmctld, slurmd, slurm-client, munge) and
#                              start munged, slurmctld and slurmd; waits for the node
#   bash .ci/slurm.sh stop     stop the daemons this script started
#
# It does something only as root on Debian (apt-get); elsewhere it says so and exits 0, and
# the tests that need sbatch skip, saying why. The configuration: this machine is the
# controller and the one node, with all its cores (CPUs = nproc), select/cons_tres,
# proctrack/linuxproc, task/none; one partition "cpu", the default. State lives under
# /var/lib/evorobotpy2-slurm; the daemons' pids in its run/ folder.
set -euo pipefail

STATE=/var/lib/evorobotpy2-slurm
CONF=/etc/slurm/slurm.conf

can_run() {
    if [ "$(id -u)" != 0 ] || ! command -v apt-get > /dev/null || [ ! -f /etc/debian_version ]; then
        echo "slurm.sh: not root on Debian: no SLURM started (the SLURM tests will skip)"
        return 1
    fi
}

install() {
    if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null \
        || ! command -v sbatch > /dev/null || ! command -v munged > /dev/null; then
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
            slurmctld slurmd slurm-client munge > "$STATE/apt.log" 2>&1 \
            || { echo "slurm.sh: apt-get failed, see $STATE/apt.log"; return 1; }
    fi
}

configure() {
    local host cpus memory
    host=$(hostname -s)
    cpus=$(nproc)
    memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
    mkdir -p /etc/slurm "$STATE/spool/ctld" "$STATE/spool/d" "$STATE/run" "$STATE/log"
    cat > "$CONF" <<EOF
# Written by evorobotpy2's .ci/slurm.sh: one machine as controller and node.
ClusterName=evorobotpy2
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/spool/ctld
SlurmdSpoolDir=$STATE/spool/d
SlurmctldPidFile=$STATE/run/slurmctld.pid
SlurmdPidFile=$STATE/run/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=cpu Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    if [ ! -s /etc/munge/munge.key ]; then
        mkdir -p /etc/munge
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2> /dev/null
    fi
    chown munge:munge /etc/munge/munge.key 2> /dev/null || true
    chmod 400 /etc/munge/munge.key
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge 2> /dev/null || true
}

start() {
    can_run || return 0
    mkdir -p "$STATE"
    install
    configure
    if ! pgrep -x munged > /dev/null; then
        if id munge > /dev/null 2>&1; then
            su -s /bin/sh munge -c "munged" || munged --force
        else
            munged --force
        fi
        echo munged > "$STATE/run/started"
    fi
    pgrep -x slurmctld > /dev/null || { slurmctld; echo slurmctld >> "$STATE/run/started"; }
    pgrep -x slurmd > /dev/null || { slurmd; echo slurmd >> "$STATE/run/started"; }
    for _ in $(seq 60); do
        if sinfo -h -o "%T" 2> /dev/null | grep -qE "^(idle|mixed|allocated)"; then
            echo "slurm.sh: SLURM is up: $(sinfo -h -o '%P %D %c %T' | head -1)"
            return 0
        fi
        scontrol update nodename="$(hostname -s)" state=resume > /dev/null 2>&1 || true
        sleep 1
    done
    echo "slurm.sh: the node did not come up; see $STATE/log/" >&2
    sinfo >&2 || true
    return 1
}

stop() {
    [ -f "$STATE/run/started" ] || return 0
    for daemon in slurmd slurmctld munged; do
        if grep -qx "$daemon" "$STATE/run/started"; then
            pkill -x "$daemon" || true
        fi
    done
    rm -f "$STATE/run/started"
    echo "slurm.sh: stopped the daemons it started"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    *) echo "usage: bash .ci/slurm.sh start|stop" >&2; exit 2 ;;
esac
