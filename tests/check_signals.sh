#!/bin/sh
# check_signals.sh - a run stopped by SIGTERM, by two SIGTERMs 0.2 s apart (SLURM signals every
# process of a job and its batch script forwards one more) or by SIGINT finishes the
# realizations in progress, writes them and exits with status 75 (interrupted: resume with the
# same command, which the hint prints with --shard for a shard), on 2 threads and on 1; a
# second Ctrl-C 2 s after the first quits at once.
# The signals land while the networks (W = 32: METIS orders them, whose signal handlers once
# crashed a 2-thread run, runner.c) are factorized. Each case runs on the same store, so it
# also checks that nothing is left running or pending with an attempt spent.
# Usage: MOTORNET=build/motornet sh tests/check_signals.sh
check_name=signals
. "$(dirname "$0")/lib.sh"

cat >"$T/job.yaml" <<'EOF'
name: signals
W: 32
Q: 0.25
kappa: 1e-3
f0: 0
realizations: 16
seed: 1
measure: [linear]
EOF
db="$T/s.db"
count() { q "$db" "SELECT count(*) FROM realizations WHERE $1"; }

# start_run THREADS [ARGS]: a run in the background (SIGINT at its default, as from a
# terminal), returning once THREADS realizations are running; $pid, and the ids running in
# $T/ids.
start_run() {
    n=$1
    shift
    env --default-signal=INT "$M" run "$T/job.yaml" --db "$db" --threads "$n" --quiet "$@" \
        2>"$T/err" &
    pid=$!
    i=0
    while [ "$(count "status = 'running'" 2>/dev/null)" != "$n" ] && [ $i -lt 600 ]; do
        sleep 0.05
        i=$((i + 1))
    done
    q "$db" "SELECT id FROM realizations WHERE status = 'running' ORDER BY id" >"$T/ids"
    sleep 0.1 # into the analysis and the factorizations
}

# check_stop NAME THREADS: the run $pid stopped cleanly after finishing what it was running.
check_stop() {
    wait $pid
    rc=$?
    running=$(cat "$T/ids" | tr '\n' ',' | sed 's/,$//')
    done_now=$(count "status = 'done' AND id IN ($running)")
    if [ $rc = 75 ] && grep -q "stopping: finishing the realizations in progress" "$T/err" &&
        grep -q "interrupted with .* (exit status 75); resume with: motornet run" "$T/err" &&
        [ "$done_now" = "$2" ] && [ "$(count "status = 'running'")" = 0 ] &&
        [ "$(count "status = 'pending' AND attempts > 0")" = 0 ]; then
        ok "$1: exit 75, all $2 in progress finished and were written"
    else
        bad "$1: exit $rc, $done_now of the $2 in progress done, $(count "status = 'running'") running, $(count "status = 'pending' AND attempts > 0") pending again"
        cat "$T/err"
    fi
}

for rep in 1 2; do
    start_run 2
    kill -TERM $pid
    check_stop "SIGTERM, 2 threads (run $rep)" 2

    start_run 2
    kill -TERM $pid
    sleep 0.2
    kill -TERM $pid
    check_stop "two SIGTERMs 0.2 s apart, 2 threads (run $rep)" 2
done

start_run 2
kill -INT $pid
sleep 0.2
kill -INT $pid # within 2 s: the same request
check_stop "two SIGINTs 0.2 s apart, 2 threads" 2

start_run 1 --shard 2/3
kill -TERM $pid
check_stop "SIGTERM, 1 thread, shard 2/3" 1
grep -q "resume with: motornet run $T/job.yaml --db $db --shard 2/3\$" "$T/err" &&
    ok "the resume hint of a shard names it: --shard 2/3" || { bad "shard resume hint"; cat "$T/err"; }

# quit at once: a second SIGINT 2 s or more after the first; the rows it leaves running are
# taken back by the next run. Only while the realizations are still in progress at 2.2 s.
start_run 2
kill -INT $pid
sleep 2.2
if kill -INT $pid 2>/dev/null; then
    wait $pid
    rc=$?
    if [ $rc = 130 ] && grep -q "quitting at once" "$T/err"; then
        ok "a second SIGINT 2.2 s after the first quits at once (exit 130)"
    else
        bad "a second SIGINT 2.2 s after the first: exit $rc"
        cat "$T/err"
    fi
else
    wait $pid
    echo "skip quit at once: the realizations finished within 2.2 s"
fi
"$M" run "$T/job.yaml" --db "$db" --threads 2 --quiet 2>"$T/err"
rc=$?
[ $rc = 0 ] && [ "$(count "status = 'done'")" = 16 ] &&
    ok "the resumed run finishes the campaign (exit 0, 16 done)" ||
    { bad "resume: exit $rc, $(count "status = 'done'") done"; cat "$T/err"; }

[ $fails -eq 0 ] && echo "check_signals: all passed" || echo "check_signals: $fails failed"
[ $fails -eq 0 ]
