#!/bin/sh
# setup.sh start|stop - a one-node SLURM cluster on this machine for tests/slurm/check_slurm.sh:
# munged, slurmctld and slurmd (Debian's munge and slurm-wlm; `make check-slurm` installs
# them) as root, with a private configuration in $MOTORNET_SLURM_DIR (default
# /tmp/motornet_slurm: slurm.conf, state, spool, logs) on ports 16817/16818, the node this
# host with CPUs=2, select/cons_tres, proctrack/linuxproc, task/none, no cgroups, no
# accounting. `start` waits until sinfo shows the node idle; `stop` stops exactly the
# daemons `start` started (their pids are kept in the directory). Use SLURM_CONF=DIR/slurm.conf
# with the SLURM commands.
set -u
D=${MOTORNET_SLURM_DIR:-/tmp/motornet_slurm}
export SLURM_CONF=$D/slurm.conf
say() { echo "slurm setup: $*"; }
die() { echo "slurm setup: $*" >&2; exit 1; }

stop() {
    for d in slurmd slurmctld munged; do
        f=$D/$d.started
        [ -f "$f" ] || continue
        pid=$(cat "$f")
        if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
            kill -TERM "$pid"
            i=0
            while kill -0 "$pid" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
            kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
            say "stopped $d (pid $pid)"
        fi
        rm -f "$f"
    done
}

wait_pidfile() { # file, seconds
    i=0
    while [ ! -s "$1" ] && [ $i -lt $(($2 * 10)) ]; do sleep 0.1; i=$((i + 1)); done
    [ -s "$1" ]
}

start() {
    [ "$(id -u)" = 0 ] || die "needs root (the daemons run as root here)"
    for b in munged slurmctld slurmd sinfo sbatch squeue; do
        command -v $b >/dev/null 2>&1 || [ -x /usr/sbin/$b ] ||
            die "$b not found: install slurm-wlm and munge (make check-slurm does)"
    done
    stop # daemons left by an earlier start of ours
    mkdir -p "$D/state" "$D/spool" "$D/log"
    # munge: a key if missing, and munged unless one already answers
    if [ ! -s /etc/munge/munge.key ]; then
        mkdir -p /etc/munge
        if command -v mungekey >/dev/null 2>&1; then mungekey -c -f -k /etc/munge/munge.key
        else dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 2>/dev/null; fi
        chown munge:munge /etc/munge/munge.key 2>/dev/null; chmod 400 /etc/munge/munge.key
        say "created /etc/munge/munge.key"
    fi
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        say "munged already running"
    else
        mkdir -p /run/munge /var/log/munge /var/lib/munge
        chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null
        chmod 755 /run/munge
        rm -f /run/munge/munged.pid
        if id munge >/dev/null 2>&1; then
            runuser -u munge -- /usr/sbin/munged || die "munged did not start"
        else
            /usr/sbin/munged --force || die "munged did not start"
        fi
        wait_pidfile /run/munge/munged.pid 10 || die "munged wrote no pid file"
        cat /run/munge/munged.pid >"$D/munged.started"
        i=0
        until munge -n 2>/dev/null | unmunge >/dev/null 2>&1; do
            i=$((i + 1)); [ $i -lt 50 ] || die "munge does not answer"; sleep 0.1
        done
        say "started munged (pid $(cat "$D/munged.started"))"
    fi
    host=$(hostname -s)
    cat >"$SLURM_CONF" <<CONF
# a one-node test cluster (tests/slurm/setup.sh)
ClusterName=motornet-test
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=600
KillWait=10
MessageTimeout=20
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    rm -f "$D/slurmctld.pid" "$D/slurmd.pid"
    /usr/sbin/slurmctld -c -f "$SLURM_CONF" || die "slurmctld did not start (see $D/log/slurmctld.log)"
    wait_pidfile "$D/slurmctld.pid" 20 || die "slurmctld wrote no pid file (see $D/log/slurmctld.log)"
    cat "$D/slurmctld.pid" >"$D/slurmctld.started"
    /usr/sbin/slurmd -f "$SLURM_CONF" -N "$host" || die "slurmd did not start (see $D/log/slurmd.log)"
    wait_pidfile "$D/slurmd.pid" 20 || die "slurmd wrote no pid file (see $D/log/slurmd.log)"
    cat "$D/slurmd.pid" >"$D/slurmd.started"
    say "started slurmctld (pid $(cat "$D/slurmctld.started")) and slurmd (pid $(cat "$D/slurmd.started"))"
    i=0
    while [ $i -lt 120 ]; do
        state=$(sinfo -h -n "$host" -o %T 2>/dev/null | head -1)
        case $state in idle) say "node $host idle after ${i}x0.5 s"; return 0 ;; esac
        case $state in down* | drain*) scontrol update NodeName="$host" State=RESUME 2>/dev/null ;; esac
        sleep 0.5; i=$((i + 1))
    done
    sinfo -N -l
    tail -20 "$D/log/slurmctld.log" "$D/log/slurmd.log"
    die "node $host not idle after 60 s (state '$state')"
}

case ${1:-} in
start) start ;;
stop) stop ;;
*) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
