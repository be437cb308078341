#!/bin/bash
# motornet-array.sbatch - one task of a motornet campaign run as a SLURM job array: task I of
# the array runs shard I/N (`motornet run JOB --shard I/N`) into a database on node-local
# scratch, and copies it back to DIR/shard_I.db every COPY_INTERVAL seconds and when it ends
# (normally, on SIGTERM from scancel or from the time limit, or on an error). A requeued or
# resubmitted task starts from the copied-back file, so done realizations never run again.
# tools/slurm/submit.sh fills in the {{...}} values and submits it; docs/CLUSTER.md.
#SBATCH --job-name={{NAME}}
#SBATCH --array=1-{{NSHARDS}}
#SBATCH --ntasks=1
#SBATCH --nodes=1
#SBATCH --cpus-per-task={{CPUS}}
#SBATCH --output={{DIR}}/logs/shard_%a.out
#SBATCH --open-mode=append
#SBATCH --requeue
#SBATCH --signal=B:TERM@{{SIGNAL_S}}
{{SBATCH_OPTIONS}}
set -u
MOTORNET={{MOTORNET}}
JOB={{DIR}}/job.yaml
DIR={{DIR}}
N={{NSHARDS}}
COPY_INTERVAL=${MOTORNET_COPY_INTERVAL:-{{COPY_INTERVAL}}}
I=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch, as a job array}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

final=$DIR/shard_$I.db
# node-local scratch (SQLite must not be written over NFS or Lustre); SLURM_JOB_ID stays the
# same when the task is requeued, so a requeue onto the same node finds its work again
work=${TMPDIR:-/tmp/$SLURM_JOB_ID}/motornet_${SLURM_ARRAY_JOB_ID:-$SLURM_JOB_ID}_shard_$I
db=$work/shard_$I.db
log() { echo "[$(date '+%F %T')] shard $I/$N on $(hostname -s): $*"; }
# Only a requeued task (SLURM_RESTART_COUNT > 0) may continue what it finds there: a first
# start that finds the directory sees a dead run's leftovers under a reused job id (a cluster
# whose job ids started again, as the test cluster's do), whose results may come from another
# binary; its DIR/shard_I.db, if any, is the state to resume from.
if [ "${SLURM_RESTART_COUNT:-0}" = 0 ] && [ -d "$work" ]; then
    log "removing $work: left by an earlier run under the same job id, not a requeue"
    rm -rf "$work"
fi
mkdir -p "$work" || { log "cannot create $work"; exit 1; }

# A consistent snapshot of the live database (merge reads it in one read transaction) copied
# to DIR under a temporary name, then renamed: DIR/shard_I.db is always a whole database.
# One copy at a time (flock), so the last one started is the last one written.
copy_back() (
    flock 9
    [ -f "$db" ] || exit 0 # nothing run yet
    rm -f "$work/snap_$1.db" "$work/snap_$1.db.lock"
    "$MOTORNET" merge "$work/snap_$1.db" "$db" --quiet &&
        cp "$work/snap_$1.db" "$final.part.$$" && mv -f "$final.part.$$" "$final"
    rc=$?
    rm -f "$work/snap_$1.db" "$work/snap_$1.db.lock" "$final.part.$$"
    exit $rc
) 9>"$work/copy.lock"

if [ -f "$final" ]; then
    "$MOTORNET" merge "$db" "$final" --quiet || { log "cannot resume from $final"; exit 1; }
    log "resuming from $final"
fi
log "running into $db with $OMP_NUM_THREADS threads (job ${SLURM_JOB_ID}, restart ${SLURM_RESTART_COUNT:-0})"

( while sleep "$COPY_INTERVAL"; do copy_back periodic || log "periodic copy-back failed"; done ) &
copier=$!
pid=
finish() {
    kill "$copier" 2>/dev/null
    if copy_back final; then
        log "copied back to $final (exit $rc)"
        rm -rf "$work"
        [ -n "${TMPDIR:-}" ] || rmdir "/tmp/$SLURM_JOB_ID" 2>/dev/null
    else
        log "COPY-BACK FAILED: the shard stays in $work on $(hostname -s)"
        [ "$rc" = 0 ] && rc=1
    fi
    exit "$rc"
}
rc=1
trap finish EXIT
trap 'log "SIGTERM: stopping the run (realizations in progress finish)"; [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null' TERM INT

"$MOTORNET" run "$JOB" --shard "$I/$N" --db "$db" --threads "$OMP_NUM_THREADS" &
pid=$!
wait "$pid"
rc=$?
while kill -0 "$pid" 2>/dev/null; do # a trapped signal ended wait early
    wait "$pid"
    rc=$?
done
log "motornet run exited with $rc"
