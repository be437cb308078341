#!/bin/sh
# check_slurm.sh - a campaign on a real SLURM (`make check-slurm`): a one-node cluster on this
# machine (tests/slurm/setup.sh), a small campaign submitted with tools/slurm/submit.sh as an
# array of 4 tasks, cancelled (scancel: SIGTERM, each task copies its shard back) once some
# shard has been copied back, resubmitted into the same directory (every task resumes from
# its copied-back shard), waited for, merged, and compared with the single-machine run of the
# same job: identical results; a second live submission is refused, a complete campaign is
# not submitted again, no -wal/-shm file appears in DIR, and a plain scancel of a shard with
# realizations in progress lets them finish and copies them back, and one that lands during
# the final copy-back lets the copy finish. Stops the daemons it
# started. Run from the repository root as root, with $MOTORNET the binary under test (default
# build/motornet).
set -u
MOTORNET=${MOTORNET:-build/motornet}
check_name=check_slurm
. tests/lib.sh
export MOTORNET=$M
export MOTORNET_SLURM_DIR=$T/slurm SLURM_CONF=$T/slurm/slurm.conf
t0=$(date +%s)
cleanup() {
    [ -n "${jobs_all:-}" ] && scancel $jobs_all 2>/dev/null
    sh tests/slurm/setup.sh stop
    if [ $fails -eq 0 ]; then rm -rf "$T"; else echo "kept $T for a look"; fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM

sh tests/slurm/setup.sh start || { bad "the cluster did not start"; exit 1; }
ok "one-node cluster: $(sinfo -h -o '%P %D node(s) %c CPUs %T')"

cat >"$T/job.yaml" <<'YAML'
name: slurm_check
W: 10
kappa: [1e-3, 1e-2]
rho_M: [0, 0.1]
f0: 0.01
realizations: 8
seed: 11
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.2, steps: 2}
YAML
N=32

done_in() { # the done realizations in the copied-back shards
    n=0
    for f in "$T"/camp/shard_*.db; do
        [ -f "$f" ] && n=$((n + $(q "$f" "SELECT count(*) FROM realizations WHERE status = 'done'")))
    done
    echo $n
}
wait_queue() { # job id, seconds: until no task of it is left in the queue
    i=0
    while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
        i=$((i + 1)); [ $i -lt $(($2 * 2)) ] || return 1; sleep 0.5
    done
}

# the single-machine reference, run while the cluster is idle
"$M" run "$T/job.yaml" --db "$T/ref.db" --threads 2 --quiet || bad "reference run"
dump "$T/ref.db" >"$T/ref.txt"
ok "single-machine run: $(q "$T/ref.db" "SELECT count(*) FROM results") results in $(($(date +%s) - t0)) s"

# 1. submit, let some shard be copied back, then cancel
export MOTORNET_COPY_INTERVAL=1 # the tasks see the submitter's environment
out=$(sh tools/slurm/submit.sh "$T/job.yaml" --shards 4 --dir "$T/camp" --time 10) || bad "submit: $out"
id1=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\).*/\1/p')
jobs_all=$id1
[ -n "$id1" ] && ok "submitted array job $id1" || { bad "no job id in: $out"; exit 1; }
out=$(sh tools/slurm/submit.sh "$T/job.yaml" --shards 4 --dir "$T/camp" --time 10 2>&1)
rc=$?
[ $rc = 2 ] && echo "$out" | grep -q "has job $id1 still queued or running" &&
    ok "a second submission into the same DIR is refused while job $id1 is live" ||
    bad "second live submission: exit $rc: $out"
[ "$(squeue -h -r -j "$id1" -o %i | wc -l)" = 4 ] && ok "4 array tasks in the queue" || bad "tasks: $(squeue -h -r -j "$id1" -o %i | tr '\n' ' ')"
i=0
while [ "$(done_in)" -lt 2 ] && [ $i -lt 240 ]; do sleep 0.25; i=$((i + 1)); done
running=$(squeue -h -r -j "$id1" -t R -o %i | wc -l)
scancel "$id1"
wait_queue "$id1" 60 || bad "job $id1 still queued 60 s after scancel"
d1=$(done_in)
[ "$d1" -ge 2 ] && [ "$d1" -lt $N ] && ok "cancelled with $d1 of $N done in the copied-back shards" ||
    bad "cancel: $d1 of $N done"
# On an idle machine the running tasks may all have finished before the cancel: the SIGTERM
# path is then not exercised this time, which is said, not failed.
if [ "$running" -gt 0 ] && ! grep -q "SIGTERM" "$T"/camp/logs/shard_*.out; then
    # a task that finished between squeue and scancel logs no SIGTERM either
    grep -q "SIGTERM\|copied back" "$T"/camp/logs/shard_*.out && ok "the $running running task(s) ended and copied their shard back" || bad "no SIGTERM in the logs"
elif [ "$running" -gt 0 ]; then
    ok "a task took the SIGTERM and copied its shard back"
else
    echo "note: no task was running at the cancel (all running ones had finished): SIGTERM not exercised"
fi

for i in 1 2 3 4; do # what each shard copied back
    d=0 # (sqlite3 would create a missing file)
    [ -f "$T/camp/shard_$i.db" ] && d=$(q "$T/camp/shard_$i.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
    eval "d1_$i=$d"
    st=none # the task's exit status, written when it copied back for the last time
    [ -f "$T/camp/logs/shard_$i.status" ] && st=$(cat "$T/camp/logs/shard_$i.status")
    eval "st1_$i=$st"
done

# 2. resubmit into the same directory: the incomplete shards' tasks resume
out=$(sh tools/slurm/submit.sh "$T/job.yaml" --shards 4 --dir "$T/camp" --time 10) || bad "resubmit: $out"
id2=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\).*/\1/p')
jobs_all="$id1 $id2"
wait_queue "$id2" 240 || bad "job $id2 not finished after 240 s"
resumed=$(grep -l "resuming from" "$T"/camp/logs/shard_*.out | wc -l)
# the shards cut mid-way by the cancel (some done, not all of their share) must resume; on an
# idle machine every task that ran may have finished its whole shard first (complete shards
# are not resubmitted), and then there is nothing to resume, which is said, not failed
partial=0
for i in 1 2 3 4; do
    eval "d=\$d1_$i st=\$st1_$i"
    [ "$d" -gt 0 ] && [ "$st" != 0 ] && partial=$((partial + 1))
done
if [ "$resumed" -ge "$partial" ] && [ "$resumed" -ge 1 ]; then
    ok "$resumed tasks resumed from their copied-back shard ($partial cut mid-shard)"
elif [ "$partial" = 0 ]; then
    echo "note: no shard was cut mid-way by the cancel (each that ran finished): nothing to resume"
else
    bad "$resumed tasks resumed, $partial shards were cut mid-way"
fi
# what a resumed task found done (motornet run: "D done, R to run", the last such line of its
# log) is at least what its shard had copied back
short=0
for f in $(grep -l "resuming from" "$T"/camp/logs/shard_*.out); do
    i=$(basename "$f" .out | sed 's/shard_//')
    d2=$(awk '/ done, [0-9]+ to run on /{ d = $1 } END { print d + 0 }' "$f")
    [ "$d2" -ge "$(eval echo \$d1_$i)" ] || { short=1; echo "     shard $i started with $d2 done, had $(eval echo \$d1_$i)"; }
done
[ $short = 0 ] && ok "each resumed task started with at least what its shard had copied back: nothing done ran again" ||
    bad "a resumed task started with less than its shard had copied back"
[ "$(done_in)" = $N ] && ok "all $N done in the 4 shard files" || bad "$(done_in) of $N done"
ls "$T"/camp/shard_*.db.part.* >/dev/null 2>&1 && bad "partial copies left" || ok "no partial copies left"

out=$(sh tools/slurm/submit.sh "$T/job.yaml" --shards 4 --dir "$T/camp" --time 10) &&
    echo "$out" | grep -q "every shard in .* is complete: nothing to submit" &&
    ok "a resubmission of a complete campaign submits nothing" || bad "resubmission of complete shards: $out"

# 3. merge (as docs/CLUSTER.md says) and compare with the single-machine run
"$M" merge --rollback-journal "$T/camp/campaign.db" "$T"/camp/shard_*.db 2>"$T/merge.err" || { bad "merge"; cat "$T/merge.err"; }
"$M" status --db "$T/camp/campaign.db" >/dev/null
wal=$(ls "$T"/camp/*-wal "$T"/camp/*-shm 2>/dev/null | wc -l)
[ "$wal" = 0 ] && ok "no -wal or -shm file in DIR after the tasks, the merge and status" ||
    bad "$wal -wal/-shm files in DIR: $(ls "$T"/camp/*-wal "$T"/camp/*-shm)"
dump "$T/camp/campaign.db" >"$T/merged.txt"
cmp -s "$T/ref.txt" "$T/merged.txt" && ok "merged results identical to the single-machine run ($N realizations, $(q "$T/camp/campaign.db" "SELECT count(*) FROM curves") curve rows)" ||
    { bad "merged results differ"; diff "$T/ref.txt" "$T/merged.txt" | head -5; }
max_att=$(q "$T/camp/campaign.db" "SELECT max(attempts) FROM realizations")
echo "     most attempts of one realization: $max_att (2 = in progress at the cancel)"

# 4. a fresh submission whose job id a dead run used before (job ids start again with a new
# cluster state): task 1's node-local directory of that run holds a whole store with every G
# doubled; a first start must not continue from it (only a requeue may). The next array job
# id is not known before sbatch, so the leftovers are planted under the next 40 ids, in a
# scratch TMPDIR the tasks inherit (the script's node-local directory is under TMPDIR).
mkdir -p "$T/scratch"
for k in $(seq $((id2 + 1)) $((id2 + 40))); do
    mkdir -p "$T/scratch/motornet_${k}_shard_1"
    cp "$T/camp/campaign.db" "$T/scratch/motornet_${k}_shard_1/shard_1.db"
    sqlite3 "$T/scratch/motornet_${k}_shard_1/shard_1.db" "UPDATE results SET G = 2 * G"
done
out=$(TMPDIR=$T/scratch sh tools/slurm/submit.sh "$T/job.yaml" --shards 4 --dir "$T/camp3" --time 10) ||
    bad "submit 3: $out"
id3=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\).*/\1/p')
jobs_all="$id1 $id2 $id3"
if [ -n "$id3" ] && [ "$id3" -le $((id2 + 40)) ]; then
    wait_queue "$id3" 240 || bad "job $id3 not finished after 240 s"
    "$M" merge "$T/camp3/campaign.db" "$T"/camp3/shard_*.db 2>"$T/merge3.err" || { bad "merge 3"; cat "$T/merge3.err"; }
    dump "$T/camp3/campaign.db" >"$T/merged3.txt"
    cmp -s "$T/ref.txt" "$T/merged3.txt" && grep -q "removing .*motornet_${id3}_shard_1" "$T"/camp3/logs/shard_1.out &&
        ok "job $id3: a dead run's leftovers under its job id were removed, not continued" ||
        { bad "job $id3 continued a dead run's store:"; diff "$T/ref.txt" "$T/merged3.txt" | head -3; }
else
    bad "job id '$id3' beyond the 40 planted ones: the stale-directory check did not run"
fi
# 5. a plain scancel of a shard with realizations in progress (W = 32, each one a few s): they
# finish, are copied back and run never again. SLURM signals every process of the job, and the
# script forwards one more SIGTERM: one request to motornet.
cat >"$T/slow.yaml" <<'YAML'
name: slurm_cancel
W: 32
kappa: 1e-3
f0: 0
realizations: 6
seed: 3
measure: [linear]
YAML
mkdir -p "$T/scratch5"
out=$(TMPDIR=$T/scratch5 sh tools/slurm/submit.sh "$T/slow.yaml" --shards 1 --cpus 2 --dir "$T/camp5" --time 10) ||
    bad "submit 5: $out"
id5=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\).*/\1/p')
jobs_all="$id1 $id2 $id3 $id5"
live=
i=0
while [ -z "$live" ] && [ $i -lt 400 ]; do
    for f in "$T"/scratch5/motornet_*_shard_1/shard_1.db; do
        [ -f "$f" ] && live=$(q "$f" "SELECT group_concat(idx) FROM (SELECT idx FROM realizations WHERE status = 'running' ORDER BY idx)" 2>/dev/null)
    done
    [ -n "$live" ] || sleep 0.1
    i=$((i + 1))
done
scancel "$id5"
wait_queue "$id5" 60 || bad "job $id5 still queued 60 s after scancel"
done5=$(q "$T/camp5/shard_1.db" "SELECT group_concat(idx) FROM (SELECT idx FROM realizations WHERE status = 'done' AND idx IN (${live:-''}) ORDER BY idx)" 2>/dev/null)
if [ -n "$live" ] && [ "$done5" = "$live" ] && grep -q "motornet run exited with 75" "$T"/camp5/logs/shard_1.out &&
    [ "$(q "$T/camp5/shard_1.db" "SELECT count(*) FROM realizations WHERE status != 'done' AND attempts > 0")" = 0 ]; then
    ok "scancel: the realizations in progress ($live) finished and were copied back (exit 75)"
else
    bad "scancel: in progress '$live', done after '$done5'"; tail -n 8 "$T"/camp5/logs/shard_1.out
fi
grep -q "resume with: tools/slurm/submit.sh $T/slow.yaml .*--dir $T/camp5 " "$T"/camp5/logs/shard_1.out &&
    ok "the task's resume hint is the submit.sh command, not the scratch database" ||
    bad "resume hint in the task log"
grep "stopping\|interrupted\|exited" "$T"/camp5/logs/shard_1.out | sed 's/^/     /'

# 6. a scancel that lands while the task copies its finished shard back (motornet has exited):
# the copy finishes and no partial copy stays. A motornet whose merge (the copy-back) starts
# with a mark and a 3 s pause holds the copy open; with no periodic copy (interval 600) and a
# fresh DIR its first merge is the final copy.
cat >"$T/slow_merge.sh" <<SH
#!/bin/sh
[ "\$1" = merge ] && { touch "$T/merging"; sleep 3; }
exec "$M" "\$@"
SH
chmod +x "$T/slow_merge.sh"
out=$(MOTORNET=$T/slow_merge.sh MOTORNET_COPY_INTERVAL=600 sh tools/slurm/submit.sh "$T/job.yaml" --shards 1 --dir "$T/camp6" --time 10) ||
    bad "submit 6: $out"
id6=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\).*/\1/p')
jobs_all="$id1 $id2 $id3 $id5 $id6"
i=0
while [ ! -f "$T/merging" ] && [ $i -lt 400 ]; do sleep 0.1; i=$((i + 1)); done
scancel "$id6"
wait_queue "$id6" 60 || bad "job $id6 still queued 60 s after scancel"
[ -f "$T/merging" ] && [ "$(q "$T/camp6/shard_1.db" "SELECT count(*) FROM realizations WHERE status = 'done'" 2>/dev/null)" = $N ] &&
    ! ls "$T"/camp6/shard_1.db.part.* >/dev/null 2>&1 && grep -q "copied back" "$T/camp6/logs/shard_1.out" &&
    ok "a scancel during the final copy-back: the copy finished ($N of $N in shard_1.db), no partial copy" ||
    { bad "scancel during the copy-back"; tail -n 4 "$T/camp6/logs/shard_1.out"; ls "$T/camp6"; }

echo "check_slurm: $(($(date +%s) - t0)) s"
echo "$fails failed"
[ $fails -eq 0 ]
