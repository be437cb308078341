#!/bin/bash
# motornet-array.sbatch - one task of a motornet campaign run as a SLURM job array: task I of
# the array runs shard I/N (`motornet run JOB --shard I/N`) into a database on node-local
# scratch, and copies it back to DIR/shard_I.db every COPY_INTERVAL seconds and when it ends
# (normally, on scancel, on the time-limit warning or on an error). A requeued or resubmitted
# task starts from the copied-back file, so done realizations never run again. Exit status:
# motornet's (0 done, 1 error, 2 bad input, 75 interrupted), but 3 (some realizations stay
# failed: physics or budget, not the task's fault) ends the task as 0. On the time-limit
# warning (SIGUSR1, SIGNAL_S s before the limit) a task that finished realizations requeues
# itself. tools/slurm/submit.sh fills in the {{...}} values and submits it; docs/CLUSTER.md.
#SBATCH --job-name={{NAME}}
#SBATCH --array=1-{{NSHARDS}}
#SBATCH --ntasks=1
#SBATCH --nodes=1
#SBATCH --cpus-per-task={{CPUS}}
#SBATCH --output={{DIR}}/logs/shard_%a.out
#SBATCH --open-mode=append
#SBATCH --requeue
#SBATCH --signal=B:USR1@{{SIGNAL_S}}
{{SBATCH_OPTIONS}}
set -u
MOTORNET={{MOTORNET}}
JOB={{DIR}}/job.yaml
DIR={{DIR}}
N={{NSHARDS}}
COPY_INTERVAL=${MOTORNET_COPY_INTERVAL:-{{COPY_INTERVAL}}}
ADAPTIVE={{ADAPTIVE}}
I=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch, as a job array}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

final=$DIR/shard_$I.db
# motornet's hints name what exists after the task: the copied-back shard and the command
# that resumes it (the scratch database is gone by then)
export MOTORNET_HINT_DB=$final MOTORNET_RESUME="{{RESUME}}"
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
rm -f "$final".part.* # a copy that a SIGKILL cut

# A consistent snapshot of the live database (merge reads it in one read transaction), with
# what DIR/shard_I.db already holds merged in, so a copy never holds fewer done realizations
# than the one it replaces; written with a rollback journal (no -wal/-shm files beside it on
# the shared file system, even while it is read), copied to DIR under a temporary name, then
# renamed: DIR/shard_I.db is always a whole database. One copy at a time (flock), so the
# last one started is the last one written. A copy under way ignores SIGTERM and SIGINT (its
# merge and cp inherit that): scancel signals every process of the job at once, and a cut copy
# would lose what finished since the last one (the SIGKILL after KillWait still bounds it).
copy_back() (
    trap '' TERM INT
    flock 9
    [ -f "$db" ] || exit 0 # nothing run yet
    rm -f "$work/snap_$1.db" "$work/snap_$1.db.lock"
    old=
    [ -f "$final" ] && old=$final
    "$MOTORNET" merge --rollback-journal --extend --quiet "$work/snap_$1.db" "$db" $old &&
        cp "$work/snap_$1.db" "$final.part.$$" && mv -f "$final.part.$$" "$final"
    rc=$?
    rm -f "$work/snap_$1.db" "$work/snap_$1.db.lock" "$final.part.$$"
    exit $rc
) 9>"$work/copy.lock"

# the done count of a store (motornet status: "N realizations: D done, ...")
done_count() {
    "$MOTORNET" status --db "$1" 2>/dev/null | sed -n 's/.* realizations: \([0-9]*\) done,.*/\1/p' |
        awk '{ n += $1 } END { print n + 0 }'
}

# an adaptive campaign's next round starts from the merged campaign (docs/CLUSTER.md)
from=
[ -f "$final" ] && from=$final
[ "$ADAPTIVE" = 1 ] && [ -f "$DIR/campaign.db" ] && from="$from $DIR/campaign.db"
if [ -n "$from" ]; then
    "$MOTORNET" merge --extend --quiet "$db" $from || { log "cannot resume from $from"; exit 1; }
    log "resuming from$(echo " $from" | sed "s| $DIR/| DIR/|g") (DIR = $DIR)"
fi
done0=$(done_count "$db")
log "running into $db with $OMP_NUM_THREADS threads (job ${SLURM_JOB_ID}, restart ${SLURM_RESTART_COUNT:-0})"

( while sleep "$COPY_INTERVAL"; do copy_back periodic || log "periodic copy-back failed"; done ) &
copier=$!
pid=
requeue=0
finish() {
    kill "$copier" 2>/dev/null # (a periodic copy under way runs on: finish waits on its lock)
    trap '' TERM INT # motornet has ended: a late scancel must not cut the last copy
    if copy_back final; then
        log "copied back to $final (motornet exit $rc)"
        echo "$rc" >"$DIR/logs/shard_$I.status"
        rm -rf "$work"
        [ -n "${TMPDIR:-}" ] || rmdir "/tmp/$SLURM_JOB_ID" 2>/dev/null
    else
        log "COPY-BACK FAILED: the shard stays in $work on $(hostname -s)"
        [ "$rc" = 0 ] && rc=1
    fi
    case $rc in
    3) log "some realizations stay failed (physics or budget; motornet status --db $final): the task itself succeeded"
       rc=0 ;;
    75) if [ $requeue = 1 ] && [ "$(done_count "$final")" -gt "$done0" ]; then
            log "requeued: the next start resumes from $final"
            scontrol requeue "${SLURM_ARRAY_JOB_ID:-$SLURM_JOB_ID}_$I" 2>/dev/null ||
                scontrol requeue "$SLURM_JOB_ID" || log "scontrol requeue failed: submit again"
        elif [ $requeue = 1 ]; then
            log "no realization finished before the time limit: not requeued (a longer --time, or more --cpus)"
        fi ;;
    esac
    exit "$rc"
}
rc=1
trap finish EXIT
# SLURM signals every process of the job on scancel (SIGTERM) and this script forwards its own:
# motornet takes repeated SIGTERMs as one request (finish the realizations in progress)
stop_run() {
    log "$1: stopping the run (the realizations in progress finish, then the copy-back)"
    [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null
}
trap 'stop_run SIGTERM' TERM
trap 'stop_run SIGINT' INT
trap 'requeue=1; stop_run "time limit in {{SIGNAL_S}} s (SIGUSR1)"' USR1

"$MOTORNET" run "$JOB" --shard "$I/$N" --db "$db" --threads "$OMP_NUM_THREADS" &
pid=$!
wait "$pid"
rc=$?
while kill -0 "$pid" 2>/dev/null; do # a trapped signal ended wait early
    wait "$pid"
    rc=$?
done
log "motornet run exited with $rc"
