#!/bin/sh
# check_campaign.sh - the campaign runner end to end, with $MOTORNET (the binary under test):
# a tiny campaign killed with SIGKILL at random moments and resumed until done gives exactly
# one done row per (point, idx), an intact database and results byte-identical to an
# uninterrupted run with another thread count; resubmission adds nothing; SIGTERM stops
# cleanly; a second live runner is refused; readers work during a run; every bad job exits 2
# with its exact message and leaves the database byte-identical. Run from the repository root.
set -u
check_name=check_campaign
. tests/lib.sh

cat >"$T/tiny.yaml" <<'EOF'
name: tiny
W: [8, 10]
kappa: [1e-3, 1e-2]
rho_M: [0, 0.1]
f0: 0.01
realizations: 4
seed: 3
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.3, steps: 4}
EOF
N=32 # 2 x 2 x 2 points x 4 realizations


# 1. the reference: uninterrupted, one thread
"$M" run "$T/tiny.yaml" --db "$T/ref.db" --threads 1 --quiet
rc=$?
[ $rc -eq 0 ] && ok "uninterrupted run" || bad "uninterrupted run exit $rc"
dump "$T/ref.db" >"$T/ref.txt"
[ "$(q "$T/ref.db" "SELECT count(*) FROM results")" = $N ] && ok "$N results" || bad "result count"

# 2. SIGKILL at random moments, resume until done, two threads
kills=0
for i in 1 2 3 4 5; do
    delay=$(awk -v s="$i$$" 'BEGIN { srand(s); printf "%.2f", 0.2 + 0.8 * rand() }')
    "$M" run "$T/tiny.yaml" --db "$T/k.db" --threads 2 --quiet 2>"$T/k.err" &
    pid=$!
    sleep "$delay"
    if kill -9 $pid 2>/dev/null; then kills=$((kills + 1)); fi
    wait $pid 2>/dev/null
    echo "     kill $i after ${delay}s: $(q "$T/k.db" "SELECT count(*) FROM realizations WHERE status = 'done'") done"
done
runs=0
while [ "$(q "$T/k.db" "SELECT count(*) FROM realizations WHERE status != 'done'")" != 0 ] && [ $runs -lt 5 ]; do
    "$M" run "$T/tiny.yaml" --db "$T/k.db" --threads 2 --quiet
    runs=$((runs + 1))
done
[ $kills -ge 1 ] && ok "killed $kills times, then $runs resumes" || bad "no run was killed"
[ "$(q "$T/k.db" "SELECT count(*) FROM realizations WHERE status = 'done'")" = $N ] &&
    ok "every (point, idx) done" || bad "not all done"
[ "$(q "$T/k.db" "SELECT count(*) FROM (SELECT point_id, idx FROM realizations GROUP BY point_id, idx HAVING count(*) != 1)")" = 0 ] &&
    ok "each (point, idx) exactly once" || bad "duplicate (point, idx)"
[ "$(q "$T/k.db" "SELECT (SELECT count(*) FROM results) + 0 * 1, (SELECT count(*) FROM results s LEFT JOIN realizations r ON r.id = s.realization_id WHERE r.status IS NOT 'done'), (SELECT count(*) FROM curves c LEFT JOIN results s ON s.realization_id = c.realization_id WHERE s.realization_id IS NULL)")" = "$N|0|0" ] &&
    ok "nothing orphaned" || bad "orphaned rows"
[ "$(q "$T/k.db" "PRAGMA integrity_check")" = ok ] && ok "integrity_check" || bad "integrity_check"
dump "$T/k.db" >"$T/k.txt"
cmp -s "$T/ref.txt" "$T/k.txt" && ok "results identical to the uninterrupted 1-thread run" ||
    { bad "results differ"; diff "$T/ref.txt" "$T/k.txt" | head -5; }

# 3. resubmission adds nothing
before=$(q "$T/k.db" "SELECT (SELECT count(*) FROM points), (SELECT count(*) FROM realizations), (SELECT count(*) FROM submissions), (SELECT count(*) FROM results)")
"$M" run "$T/tiny.yaml" --db "$T/k.db" --threads 2 >"$T/re.out" 2>"$T/re.err"
rc=$?
after=$(q "$T/k.db" "SELECT (SELECT count(*) FROM points), (SELECT count(*) FROM realizations), (SELECT count(*) FROM submissions), (SELECT count(*) FROM results)")
[ $rc -eq 0 ] && [ "$before" = "$after" ] && grep -q "(0 new points, 0 new realizations)" "$T/re.err" &&
    ok "resubmission adds nothing ($after)" || bad "resubmission: exit $rc, $before -> $after"
grep -q "  n_unstable  *G  *G_se  *G_G0  *G_G0_se$" "$T/re.out" && ok "closing table" || bad "no closing table"
dump "$T/k.db" | cmp -s - "$T/k.txt" && ok "resubmission changes no result" || bad "resubmission changed results"

# 4. a new axis value adds only its points (f0 is an axis of the passive points too)
sed 's/^f0: 0.01$/f0: [0.01, 0.02]/' "$T/tiny.yaml" >"$T/tiny2.yaml"
"$M" run "$T/tiny2.yaml" --db "$T/k.db" --threads 2 >/dev/null 2>"$T/new.err"
grep -q "(8 new points, 32 new realizations)" "$T/new.err" &&
    [ "$(q "$T/k.db" "SELECT count(*) FROM realizations WHERE status = 'done'")" = 64 ] &&
    dump "$T/k.db" | grep -F -x -f "$T/k.txt" | cmp -s - "$T/k.txt" &&
    ok "a new f0 value adds 8 points, 32 realizations, the old results unchanged" ||
    { bad "new axis value"; cat "$T/new.err"; }

# 5. SIGTERM: a clean stop that says how to resume, nothing left running
"$M" run "$T/tiny.yaml" --db "$T/term.db" --threads 2 2>"$T/term.err" >/dev/null &
pid=$!
sleep 0.5
kill -TERM $pid
wait $pid
rc=$?
running=$(q "$T/term.db" "SELECT count(*) FROM realizations WHERE status = 'running'")
if [ $rc -ne 0 ] && [ "$running" = 0 ] && grep -q "resume with: motornet run" "$T/term.err"; then
    ok "SIGTERM stops cleanly"
elif [ $rc -eq 0 ]; then
    ok "SIGTERM came after the end (run finished first)"
else
    bad "SIGTERM: exit $rc, $running running"; cat "$T/term.err"
fi

# 6. during a run: readers work, status sees the runner, a second runner is refused
cat >"$T/slow.yaml" <<'EOF'
name: slow
W: 10
kappa: {logspace: [1e-3, 1e-2, 4]}
rho_M: [0, 0.1]
f0: 0.01
realizations: 10
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.3, steps: 6}
EOF
"$M" run "$T/slow.yaml" --db "$T/live.db" --threads 2 --quiet 2>"$T/live.err" &
pid=$!
i=0
while [ $i -lt 50 ] && ! "$M" status --db "$T/live.db" 2>/dev/null | grep -q "runner: pid $pid"; do
    sleep 0.1; i=$((i + 1))
done
"$M" status --db "$T/live.db" | grep -q "runner: pid $pid is writing" && ok "status sees the live runner" ||
    bad "status does not see the runner"
"$M" run "$T/slow.yaml" --db "$T/live.db" --quiet 2>"$T/second.err"
rc=$?
[ $rc -eq 1 ] && grep -q "another motornet run (pid $pid) is writing this database" "$T/second.err" &&
    ok "a second live runner is refused" || { bad "second runner: exit $rc"; cat "$T/second.err"; }
readers=0
for i in 1 2 3 4 5; do
    sqlite3 "$T/live.db" "SELECT count(*) FROM realizations WHERE status = 'done'" >/dev/null 2>"$T/reader.err" &&
        readers=$((readers + 1))
    sleep 0.1
done
kill -0 $pid 2>/dev/null && live="while the runner was live" || live="(the runner ended meanwhile)"
[ $readers = 5 ] && ok "5 sqlite3 reads $live" || { bad "reader failed"; cat "$T/reader.err"; }
kill -TERM $pid 2>/dev/null # it has shown what it had to
wait $pid
rc=$? # 75: interrupted (0: it finished first)
[ $rc = 75 ] || [ $rc = 0 ] && ok "the first runner ended cleanly" || bad "first runner failed: exit $rc"

# 7. bad jobs: exit 2, the exact message, the database byte-identical (and none created)
cp "$T/ref.db" "$T/bad.db"
n=0
for f in tests/bad_jobs/*.yaml; do
    "$M" run "$f" --db "$T/bad.db" --quiet 2>"$T/bad.err"
    rc=$?
    want="tests/bad_jobs/$(basename "$f" .yaml).expect"
    if [ $rc -ne 2 ] || ! cmp -s "$T/bad.err" "$want" || ! cmp -s "$T/bad.db" "$T/ref.db"; then
        bad "$f: exit $rc, message: $(cat "$T/bad.err")"
    fi
    n=$((n + 1))
done
"$M" run tests/bad_jobs/alias.yaml --db "$T/absent.db" 2>/dev/null
[ $? -eq 2 ] && [ ! -e "$T/absent.db" ] && ok "$n bad jobs: exit 2, exact message, db untouched, none created" ||
    bad "a bad job created a database"
"$M" validate tests/bad_jobs/zip_length.yaml 2>"$T/v.err"
[ $? -eq 2 ] && cmp -s "$T/v.err" tests/bad_jobs/zip_length.expect && ok "validate reports bad jobs too" ||
    bad "validate of a bad job"
"$M" validate "$T/tiny.yaml" | grep -q "8 points x 4 realizations = 32 realizations" && ok "validate prints the size" ||
    bad "validate size"

echo "$fails failed"
[ $fails -eq 0 ]
