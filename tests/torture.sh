#!/bin/sh
# tests/torture.sh [KILLS] - crash torture of the campaign runner ($MOTORNET, run from the
# repository root): a small campaign is started again and again and killed each time after a
# random 0-300 ms (during startup, claims, realizations and commits alike) with SIGKILL,
# SIGTERM, SIGINT, or SIGTERM followed 0-50 ms later by SIGINT (the same request to stop: only a
# second SIGINT 2 s or more after the first quits at
# once), resuming from the same database every time. When a run completes on its own the round
# is checked: PRAGMA integrity_check, every (point, idx) done exactly once, nothing orphaned,
# results identical (every stored digit) to an undisturbed one-thread run; then a new round
# starts on a fresh database, until KILLS kills (default 300) have landed. A killed run must
# end by its signal or as a clean interruption (status 75 with "interrupted"/"stopping"),
# never with a crash or a sanitizer report. Prints "survived N kills" at the end.
# TORTURE_SEED fixes the random moments (printed, to replay a failure).
set -u
check_name=torture
. tests/lib.sh
KILLS=${1:-300}
SEED=${TORTURE_SEED:-$$}

cat >"$T/job.yaml" <<'YAML'
name: torture
W: 8
Q: [0.2, 0.3]
kappa: [1e-3, 1e-2]
rho_M: [0, 0.1]
f0: 0.01
realizations: 4
seed: 11
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.1, steps: 2}
YAML
N=32


"$M" run "$T/job.yaml" --db "$T/ref.db" --threads 1 --quiet || bad "the undisturbed run failed"
dump "$T/ref.db" >"$T/ref.txt"

# The random moments: one line per attempt, "sleep_ms signal second_ms".
awk -v s="$SEED" -v n=$((KILLS * 4 + 100)) 'BEGIN { srand(s); for (i = 0; i < n; i++) {
    r = rand(); sig = r < 0.4 ? "KILL" : r < 0.65 ? "TERM" : r < 0.9 ? "INT" : "TERM+INT";
    printf "%d %s %d\n", int(rand() * 301), sig, int(rand() * 51) } }' >"$T/plan"

kills=0 rounds=0 attempts=0 by_kill=0 by_term=0 by_int=0 by_two=0
verify() { # the round's database is complete: check it against the reference
    db=$1
    [ "$(q "$db" "PRAGMA integrity_check")" = ok ] || bad "round $rounds: integrity_check"
    [ "$(q "$db" "SELECT count(*) FROM realizations WHERE status = 'done'")" = $N ] ||
        bad "round $rounds: not all $N done"
    [ "$(q "$db" "SELECT count(*) FROM (SELECT point_id, idx FROM realizations GROUP BY point_id, idx HAVING count(*) != 1)")" = 0 ] ||
        bad "round $rounds: a (point, idx) twice"
    [ "$(q "$db" "SELECT (SELECT count(*) FROM results), (SELECT count(*) FROM results s LEFT JOIN realizations r ON r.id = s.realization_id WHERE r.status IS NOT 'done'), (SELECT count(*) FROM curves c LEFT JOIN results s ON s.realization_id = c.realization_id WHERE s.realization_id IS NULL)")" = "$N|0|0" ] ||
        bad "round $rounds: orphaned or missing rows"
    dump "$db" >"$T/round.txt"
    cmp -s "$T/ref.txt" "$T/round.txt" ||
        { bad "round $rounds: results differ from the undisturbed run"; diff "$T/ref.txt" "$T/round.txt" | head -n 4; }
}
db="$T/r0.db"
while IFS=' ' read -r ms sig ms2; do
    [ $kills -ge "$KILLS" ] && break
    attempts=$((attempts + 1))
    # a shell starts background commands with SIGINT ignored: env gives it back its default,
    # as in a terminal (the runner's handler replaces it once installed)
    env --default-signal=INT "$M" run "$T/job.yaml" --db "$db" --threads 2 --quiet 2>"$T/err" &
    pid=$!
    sleep "$(awk -v m="$ms" 'BEGIN { printf "%.3f", m / 1000 }')"
    landed=0
    case $sig in
        TERM+INT) kill -TERM $pid 2>/dev/null && landed=1
                  sleep "$(awk -v m="$ms2" 'BEGIN { printf "%.3f", m / 1000 }')"
                  kill -INT $pid 2>/dev/null ;;
        *) kill -"$sig" $pid 2>/dev/null && landed=1 ;;
    esac
    wait $pid 2>/dev/null
    rc=$?
    if grep -Eq "Sanitizer|runtime error|Segmentation|Aborted" "$T/err"; then
        bad "attempt $attempts ($sig after $ms ms): a crash:"; head -n 20 "$T/err"
    fi
    if [ $landed = 1 ] && [ $rc -ne 0 ]; then
        case $rc in
            137|143|130) ;;                                  # ended by the signal itself
            75) grep -Eq "interrupted|stopping" "$T/err" ||
                   { bad "attempt $attempts ($sig): status 75 without an interruption:"; cat "$T/err"; } ;;
            *) bad "attempt $attempts ($sig after $ms ms): exit status $rc"; cat "$T/err" ;;
        esac
        kills=$((kills + 1))
        case $sig in KILL) by_kill=$((by_kill + 1)) ;; TERM) by_term=$((by_term + 1)) ;;
                     INT) by_int=$((by_int + 1)) ;; *) by_two=$((by_two + 1)) ;; esac
    elif [ $rc -ne 0 ]; then
        bad "attempt $attempts: a run that was not killed exited $rc"; cat "$T/err"
    else # finished on its own (the signal came too late): the round is complete
        rounds=$((rounds + 1))
        verify "$db"
        echo "     round $rounds complete after $kills kills in all"
        rm -f "$db" "$db"-* "$db".lock
        db="$T/r$rounds.db"
    fi
    [ -n "${TORTURE_VERBOSE:-}" ] && [ -e "$db" ] && echo "     attempt $attempts: $sig after $ms ms: exit $rc, $(q "$db" "SELECT count(*) FROM realizations WHERE status = 'done'" 2>/dev/null) done"
    [ $fails -gt 0 ] && break
done <"$T/plan"
# the last round: resume it to the end and check it too
if [ $fails -eq 0 ]; then
    n=0
    until "$M" run "$T/job.yaml" --db "$db" --threads 2 --quiet 2>"$T/err"; do
        n=$((n + 1)); [ $n -ge 3 ] && { bad "the last round does not complete"; cat "$T/err"; break; }
    done
    rounds=$((rounds + 1))
    verify "$db"
fi
echo "seed $SEED: $attempts runs, $kills kills ($by_kill SIGKILL, $by_term SIGTERM, $by_int SIGINT, $by_two SIGTERM+SIGINT), $rounds complete rounds of $N realizations checked"
if [ $fails -eq 0 ] && [ $kills -ge "$KILLS" ]; then
    echo "survived $kills kills"
else
    echo "torture: $fails failures after $kills kills"
    exit 1
fi
