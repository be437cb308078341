#!/bin/sh
# check_limits.sh - resource limits, with $MOTORNET (run from the repository root). Memory:
# a network estimated above the limit is refused before it is built, by realize, validate and
# run (nothing written), with the estimate, the limit and how to override it; --max-memory and
# the job's max_memory override it; the estimate is above the measured peak RSS of a real
# realization (not under ASan, which inflates RSS). Budget: realizations stopped by
# relax.max_iter or relax.max_seconds are recorded 'failed' with the reason and no results,
# none is left 'running', the run exits 1; a realization within its budget is 'done'. Fallback:
# a relaxation by another method stopped on its budget goes on with newton, counted in
# realizations.relax_fallback (relax.fallback: none keeps the stop, under another point hash).
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
T=$(mktemp -d /tmp/motornet_limits.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
q() { sqlite3 "$1" "$2"; }

# ---- memory
"$M" realize --W 4096 --json >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] && grep -q "W=4096 n_sub=2 Q=0.25 needs an estimated [0-9.]* GB per realization, over the limit of [0-9.]* GB (half of this machine's memory): raise it with --max-memory GB" "$T/err" &&
    ok "realize W=4096 refused: $(cat "$T/err")" || bad "realize W=4096: exit $rc: $(cat "$T/err")"
"$M" realize --W 64 --max-memory 0.01 --json >"$T/out" 2>"$T/err"
[ $? -eq 2 ] && grep -q "over the limit of 0.01 GB (--max-memory)" "$T/err" && ! [ -s "$T/out" ] &&
    ok "realize --max-memory 0.01 refuses W=64" || bad "realize --max-memory: $(cat "$T/err")"
"$M" realize --W 8 --max-memory 0.5 --json >"$T/out" 2>"$T/err" && grep -q '"n_nodes"' "$T/out" &&
    ok "realize W=8 within --max-memory 0.5 runs" || bad "realize W=8: $(cat "$T/err")"
"$M" realize --W 8 --max-memory -1 >"$T/out" 2>"$T/err"
[ $? -eq 2 ] && grep -q -- "--max-memory must be >= 0" "$T/err" && ok "negative --max-memory refused" ||
    bad "negative --max-memory"
printf 'name: big\nW: [16, 256]\nmax_memory: 0.05\n' >"$T/big.yaml"
"$M" run "$T/big.yaml" --db "$T/big.db" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] && grep -q "big.yaml: W=256 n_sub=2 Q=0.25 needs an estimated [0-9.]* GB per realization, over the limit of 0.05 GB (max_memory in the job): use fewer --threads, or raise the limit with --max-memory GB (max_memory: GB in the job)" "$T/err" &&
    ! [ -e "$T/big.db" ] && ok "run refuses the job's largest point, writes nothing" ||
    bad "run over max_memory: exit $rc: $(cat "$T/err")"
"$M" validate "$T/big.yaml" >"$T/out" 2>"$T/err"
[ $? -eq 2 ] && grep -q "over the limit of 0.05 GB" "$T/err" && ok "validate refuses it too" || bad "validate over max_memory"
"$M" validate "$T/big.yaml" --max-memory 1 >"$T/out" 2>"$T/err" && grep -q "estimated memory:" "$T/out" &&
    ok "--max-memory 1 overrides the job's max_memory: $(grep "estimated memory" "$T/out")" || bad "--max-memory override: $(cat "$T/err")"
printf 'name: bad\nmax_memory: 0\n' >"$T/bad.yaml"
"$M" validate "$T/bad.yaml" 2>"$T/err"
[ $? -eq 2 ] && grep -q "bad.yaml:2:13: max_memory: 0 is out of range" "$T/err" && ok "max_memory: 0 refused" ||
    bad "max_memory 0: $(cat "$T/err")"
if [ -z "${MOTORNET_ASAN:-}" ] && [ -x /usr/bin/time ]; then
    /usr/bin/time -f %M "$M" realize --W 32 --Q 0 --kappa 1e-3 --seed 2 --json >/dev/null 2>"$T/rss"
    rss=$(tail -n 1 "$T/rss")
    printf 'name: est\nW: 32\nQ: 0\n' >"$T/est.yaml"
    est=$("$M" validate "$T/est.yaml" --threads 1 | sed -n 's/^estimated memory: \([0-9.e+]*\) MB.*/\1/p')
    awk -v r="$rss" -v e="$est" 'BEGIN { exit !(e * 1000 >= r * 1.024 && e * 1000 <= 3 * r * 1.024) }' &&
        ok "estimate $est MB is above the measured peak RSS $((rss / 1000)) MB of W=32 Q=0 (and within 3x)" ||
        bad "estimate $est MB vs peak RSS $rss KB"
fi

# ---- iteration and time budgets
cat >"$T/budget.yaml" <<'YAML'
name: budget
W: 16
kappa: 1e-3
rho_M: [0, 0.1]
f0: 0.05
realizations: 2
relax: {max_iter: 2}
YAML
"$M" run "$T/budget.yaml" --db "$T/b.db" --threads 2 --quiet --max-attempts 1 2>"$T/err"
rc=$?
[ $rc -eq 3 ] && ok "a run whose realizations are over budget exits 3 (they stay failed)" || bad "budget run exit $rc"
[ "$(q "$T/b.db" "SELECT count(*) FROM realizations WHERE status = 'failed' AND error LIKE 'over budget: relax.max_iter = 2 reached%'")" = 4 ] &&
    ok "max_iter: all 4 'failed': $(q "$T/b.db" "SELECT error FROM realizations LIMIT 1")" ||
    bad "max_iter: $(q "$T/b.db" "SELECT status, error FROM realizations")"
[ "$(q "$T/b.db" "SELECT (SELECT count(*) FROM results) || '|' || (SELECT count(*) FROM realizations WHERE status IN ('running', 'done'))")" = "0|0" ] &&
    ok "no results stored, nothing left running or done" || bad "budget left results or running rows"
printf 'name: slow\nW: 32\nkappa: 1e-3\nrho_M: 0.1\nf0: 0.05\nrealizations: 1\nrelax: {max_seconds: 0.05}\n' >"$T/slow.yaml"
start=$(date +%s)
"$M" run "$T/slow.yaml" --db "$T/b.db" --quiet --max-attempts 1 2>"$T/err"
rc=$?
[ $rc -eq 3 ] && [ "$(q "$T/b.db" "SELECT count(*) FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'slow' AND r.status = 'failed' AND r.failure = 'retry' AND r.error LIKE 'over budget: relax.max_seconds = 0.05 s used up%'")" = 1 ] &&
    ok "max_seconds: 'failed' after $(( $(date +%s) - start )) s: $(q "$T/b.db" "SELECT error FROM realizations ORDER BY id DESC LIMIT 1")" ||
    bad "max_seconds: exit $rc: $(q "$T/b.db" "SELECT status, error FROM realizations ORDER BY id DESC LIMIT 1")"
"$M" status --db "$T/b.db" | grep -q "campaign 'slow'.*1 failed" && ok "status counts it failed" || bad "status"
printf 'name: fine\nW: 8\nrealizations: 2\nrelax: {max_iter: 2000, max_seconds: 600}\n' >"$T/fine.yaml"
"$M" run "$T/fine.yaml" --db "$T/b.db" --quiet &&
    [ "$(q "$T/b.db" "SELECT count(*) FROM results s JOIN realizations r ON r.id = s.realization_id WHERE r.status = 'done' AND s.converged = 1")" = 2 ] &&
    ok "within budget: done and converged" || bad "within budget"

# ---- fallback to newton: gsl-cg stalls (no_progress) above ftol 1e-12 on passive W = 8
# networks, at max force 2e-9 .. 1.2e-8; newton converges from there, in 2 of the 3 relaxations
# (the state, G_fd's two). With fallback: none those stalls are beyond REALIZE_STALL_FACTOR =
# 1e3 ftol: 'failed', nothing stored; at ftol 1e-10 (fb_floor) they are within it: results
# with converged = 0.
printf 'name: fb\nW: 8\nkappa: 1e-3\nrealizations: 2\nrelax: {method: gsl-cg, ftol: 1e-12}\n' >"$T/fb.yaml"
sed -e 's/name: fb/name: fb_none/' -e 's/}/, fallback: none}/' "$T/fb.yaml" >"$T/fb_none.yaml"
sed -e 's/name: fb_none/name: fb_floor/' -e 's/1e-12/1e-10/' "$T/fb_none.yaml" >"$T/fb_floor.yaml"
"$M" run "$T/fb.yaml" --db "$T/f.db" --quiet && "$M" run "$T/fb_floor.yaml" --db "$T/f.db" --quiet
"$M" run "$T/fb_none.yaml" --db "$T/f.db" --quiet --max-attempts 1 2>/dev/null
rc=$?
fb=$(q "$T/f.db" "SELECT group_concat(c.name || ':' || r.status || ':' || r.stop_reason || ':' || r.relax_fallback || ':' || s.converged || ':' || (s.max_force <= p.settings ->> '$.relax.ftol') || ':' || (s.max_force <= 1e3 * (p.settings ->> '$.relax.ftol')), ' ') FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id JOIN results s ON s.realization_id = r.id ORDER BY c.name, r.idx")
[ "$fb" = "fb:done:converged:2:1:1:1 fb:done:converged:2:1:1:1 fb_floor:done:no_progress:0:0:0:1 fb_floor:done:no_progress:0:0:0:1" ] &&
    ok "gsl-cg's no_progress continued by newton (2 relaxations each, converged); with fallback: none a result within 1e3 ftol 1e-10: $fb" ||
    bad "fallback: $fb"
none="SELECT count(*) FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fb_none'"
[ $rc -eq 3 ] && [ "$(q "$T/f.db" "$none AND r.status = 'failed' AND r.failure = 'repeats' AND r.stop_reason IS NULL AND r.error LIKE 'stalled above the rounding floor: no step lowers the energy (no_progress) at max force %e-0_ > 1000 ftol = 1e-09 (%): not the equilibrium asked for, nothing stored' AND NOT EXISTS (SELECT 1 FROM results s WHERE s.realization_id = r.id)")" = 2 ] &&
    ok "with fallback: none and ftol 1e-12 the stalls are beyond 1e3 ftol: 'failed', nothing stored: $(q "$T/f.db" "SELECT r.error FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fb_none' LIMIT 1")" ||
    bad "stall beyond 1e3 ftol: exit $rc, $(q "$T/f.db" "SELECT status, stop_reason, error FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fb_none'")"
[ "$(q "$T/f.db" "SELECT count(DISTINCT hash) || ' ' || (SELECT count(*) FROM attempts WHERE relax LIKE '%\"fallback\":\"none\"%') FROM points")" = "2 4" ] &&
    ok "fallback: none is the same point (a budget, not physics), its attempts say so" || bad "fallback points: $(q "$T/f.db" "SELECT hash, settings FROM points")"
printf 'name: fbfail\nW: 16\nkappa: 1e-3\nrho_M: 0.1\nf0: 0.05\nrealizations: 1\nrelax: {method: trust, max_iter: 2}\n' >"$T/fbfail.yaml"
"$M" run "$T/fbfail.yaml" --db "$T/f.db" --quiet --max-attempts 1 2>/dev/null
[ "$(q "$T/f.db" "SELECT count(*) FROM realizations WHERE status = 'failed' AND relax_fallback IS NULL AND error LIKE 'over budget: relax.max_iter = 2 reached (16 iterations in all, 4 relaxations continued by newton,%'")" = 1 ] &&
    ok "trust and then newton over budget in all 4 relaxations (state, G_fd's two, the twin): failed, $(q "$T/f.db" "SELECT error FROM realizations WHERE status = 'failed' AND error LIKE 'over budget%'")" ||
    bad "fallback over budget: $(q "$T/f.db" "SELECT status, relax_fallback, error FROM realizations WHERE status != 'done'")"
# ---- a failure that repeats (iteration cap, stall) is not retried: fbfail again with 3
# attempts claims nothing and has 0 to run; --retry-failed retries it (attempts 2)
"$M" run "$T/fbfail.yaml" --db "$T/f.db" 2>"$T/err" >/dev/null
rc=$?
fbq="SELECT r.attempts FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fbfail'"
[ $rc -eq 3 ] && [ "$(q "$T/f.db" "$fbq")" = 1 ] && grep -q "0 to run" "$T/err" &&
    grep -q "stay failed: 1 failed the same way at every attempt with these relaxer settings" "$T/err" &&
    ok "an iteration-cap failure is not claimed again (attempts 1 of 3, 0 to run, exit 3)" ||
    bad "repeat retry: exit $rc, attempts $(q "$T/f.db" "$fbq"): $(cat "$T/err")"
"$M" run "$T/fb_none.yaml" --db "$T/f.db" --quiet 2>/dev/null
[ "$(q "$T/f.db" "SELECT group_concat(r.attempts) FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fb_none'")" = "1,1" ] &&
    ok "nor a stall (fb_none: attempts 1, 1)" || bad "stall retried: $(q "$T/f.db" "SELECT attempts, error FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fb_none'")"
"$M" run "$T/fbfail.yaml" --db "$T/f.db" --quiet --retry-failed 2>/dev/null
[ "$(q "$T/f.db" "$fbq")" = 2 ] &&
    ok "--retry-failed retries it (attempts 2), and it fails the same way again" ||
    bad "--retry-failed: attempts $(q "$T/f.db" "$fbq")"
# ---- a larger budget is the same point: the failure is retried with it, and the store
# records what each attempt ran with
sed 's/max_iter: 2}/max_iter: 20000}/' "$T/fbfail.yaml" >"$T/fbmore.yaml"
"$M" run "$T/fbmore.yaml" --db "$T/f.db" >/dev/null 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && grep -q "(0 new points, 0 new realizations)" "$T/err" && [ "$(q "$T/f.db" "$fbq")" = 3 ] &&
    [ "$(q "$T/f.db" "SELECT group_concat(a.status || ':' || (a.relax ->> '$.max_iter'), ' ') FROM attempts a JOIN realizations r ON r.id = a.realization_id JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fbfail' ORDER BY a.attempt")" = "failed:2 failed:2 done:20000" ] &&
    ok "relax.max_iter 2 -> 20000: no new point, the failed realization retried and done (exit 0)" ||
    bad "larger budget: exit $rc, attempts $(q "$T/f.db" "$fbq"): $(cat "$T/err")"
echo "limits: $fails failed"
[ $fails -eq 0 ]
