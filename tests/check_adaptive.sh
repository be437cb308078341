#!/bin/sh
# check_adaptive.sh - adaptive sampling end to end (docs/ADAPTIVE.md), with $MOTORNET: on
# jobs/adaptive.yaml, a W = 16 grid with f0 = 0 (passive: G/G0 exactly 1), 0.004 (below the
# dipole threshold: quiet) and 0.02 (above it: noisy) under {min: 2, max: 12, target: 0.2, of:
# G_G0}, the passive and the quiet point stop at min and the noisy one grows; an SQL query of
# its own (not the program's) checks that every batch added was called for and that every
# point ends at the target, at max or failing (most of its realizations failed); the same
# store on 1 and 2 threads, after SIGKILLs and resumes, and from shards run in rounds and
# merged; a changed rule is caught up at the next run; status shows the rule and each
# point's state; idx keeps its seed (the fixed campaign's results); a point that fails in
# the majority stops growing; a grouped rule grows the points of a group together. Run from
# the repository root.
set -u
check_name=check_adaptive
. tests/lib.sh

cp jobs/adaptive.yaml "$T/a.yaml" # {min: 2, max: 12, target: 0.2, of: G_G0}, f0 = 0, 0.004, 0.02
# newton: the counts below (which realizations fail under a cap, which point is noisy) are
# those of its trajectories
echo 'relax: {method: newton}' >>"$T/a.yaml"

# dump (lib.sh) names each point by its f0: a fixed campaign's point has another hash
dump_key=p.f0
# n per point, by f0
counts() {
    q "$1" "SELECT group_concat(f0 || ':' || n, ' ') FROM (SELECT p.f0, count(r.id) AS n
        FROM points p LEFT JOIN realizations r ON r.point_id = p.id GROUP BY p.id ORDER BY p.f0)"
}
# The rule checked from the results alone: for each point and each k = min, min + batch, ..
# n, the relative standard error of the mean of G/G0 over the stable (G >= 0) done
# realizations with idx < k, and the failed ones among them. Prints "f0 k n usable rse failed"
# per line, rse 1e308 below 2 values.
rse_table() { # DB MIN BATCH
    q "$1" "WITH RECURSIVE ks(point_id, k, n) AS (
        SELECT p.id, $2, (SELECT count(*) FROM realizations WHERE point_id = p.id) FROM points p
        UNION ALL SELECT point_id, k + $3, n FROM ks WHERE k + $3 <= n),
      v AS (SELECT r.point_id, r.idx, s.G / s.G0 AS x FROM realizations r
        JOIN results s ON s.realization_id = r.id WHERE r.status = 'done' AND s.G >= 0),
      m AS (SELECT ks.point_id, ks.k, ks.n, count(v.x) AS u, avg(v.x) AS mean,
        (SELECT count(*) FROM realizations f WHERE f.point_id = ks.point_id AND f.idx < ks.k
         AND f.status = 'failed') AS nf FROM ks
        LEFT JOIN v ON v.point_id = ks.point_id AND v.idx < ks.k GROUP BY ks.point_id, ks.k)
      SELECT p.f0, m.k, m.n, m.u, CASE WHEN m.u < 2 THEN 1e308 ELSE
        sqrt(sum((v.x - m.mean) * (v.x - m.mean)) / (m.u - 1) / m.u) / abs(m.mean) END, m.nf
      FROM m JOIN points p ON p.id = m.point_id
      LEFT JOIN v ON v.point_id = m.point_id AND v.idx < m.k
      GROUP BY m.point_id, m.k ORDER BY p.f0, m.k"
}
# Violations of the rule with target TARGET, max MAX and min MIN in a rse_table: a batch
# added although it was not due, or a point that stopped before max although it was. Due:
# fewer than MIN of the k rows done (k - failed; all k are finished) or rse above the target,
# and no more than half of the k rows failed.
violations() { # TABLE TARGET MAX MIN
    awk -F'|' -v t="$2" -v mx="$3" -v mn="${4:-2}" '{
        due = ($5 > t || $2 - $6 < mn) && 2 * $6 <= $2 && $2 < mx
        if (($2 < $3 && !due) || ($2 == $3 && due))
            print "     violation: f0 " $1 " k " $2 " n " $3 " rse " $5 " failed " $6 }' "$1"
}

# 0. validate: the grid's range, min to max realizations a point
"$M" validate "$T/a.yaml" >"$T/v.out" || bad "validate exit"
grep -q "^3 points x 2..12 realizations (adaptive: batches of 2 until the relative standard error of the mean of G_G0 <= 0.2) = 6..36 realizations$" "$T/v.out" &&
    grep -q "^estimated cost: .* \.\. .* CPU" "$T/v.out" && ok "validate: 6..36 realizations and a cost range" ||
    { bad "validate"; cat "$T/v.out"; }

# 1. one thread: the passive and the quiet point stop at min, the noisy one grows to 8
"$M" run "$T/a.yaml" --db "$T/ref.db" --threads 1 >"$T/ref.out" 2>"$T/ref.err" ||
    { bad "reference run"; cat "$T/ref.err"; }
dump "$T/ref.db" >"$T/ref.txt"
c=$(counts "$T/ref.db")
[ "$c" = "0.0:2 0.004:2 0.02:8" ] && ok "n per point (f0:n): $c" || bad "n per point: $c"
[ "$(q "$T/ref.db" "SELECT count(*), total(s.G = s.G0) FROM results s JOIN realizations r ON
    r.id = s.realization_id JOIN points p ON p.id = r.point_id WHERE p.f0 = 0")" = "2|2.0" ] &&
    ok "passive point: G/G0 exactly 1 in both realizations" || bad "passive G/G0"
[ "$(q "$T/ref.db" "SELECT count(*) FROM realizations WHERE status != 'done'")" = 0 ] &&
    [ "$(q "$T/ref.db" "SELECT count(*) FROM points p WHERE (SELECT max(idx) + 1 FROM realizations
        WHERE point_id = p.id) != (SELECT count(*) FROM realizations WHERE point_id = p.id)")" = 0 ] &&
    ok "all done, every point's rows idx 0 .. n - 1" || bad "rows not done or not a prefix"
rse_table "$T/ref.db" 2 2 >"$T/rse.txt"
cat "$T/rse.txt" | sed 's/^/     f0|k|n|usable|rse|failed: /'
[ "$(wc -l <"$T/rse.txt")" -eq 6 ] && [ -z "$(violations "$T/rse.txt" 0.2 12)" ] &&
    ok "SQL: each of the 3 batches added had rse > 0.2; every point ends with rse <= 0.2 or n = 12" ||
    { bad "rule violated"; violations "$T/rse.txt" 0.2 12; }
awk -F'|' '$1 == 0.02 && $2 == 8 { exit !($5 > 0.19 && $5 < 0.2) }' "$T/rse.txt" &&
    ok "the noisy point met the target at n = 8 (rse 0.19..0.2)" || bad "noisy point's final rse"
grep -Eq "0.02 +dipole .* met \(0.194\)" "$T/ref.out" && ok "run's closing table shows the state" ||
    { bad "closing table"; cat "$T/ref.out"; }
"$M" summary --db "$T/ref.db" >"$T/sum.out" && grep -Eq "0.02 +dipole .* met \(0.194\)" "$T/sum.out" &&
    grep -Eq "0.004 +dipole .* met \(0.00194\)" "$T/sum.out" &&
    ok "summary shows each point's state under the campaign's stored rule" ||
    { bad "summary"; cat "$T/sum.out"; }
grep -q "3 points x 2..12 realizations (adaptive" "$T/ref.err" && ok "run's plan shows the rule" ||
    bad "plan: $(head -1 "$T/ref.err")"

# 2. two threads: the same store
"$M" run "$T/a.yaml" --db "$T/t2.db" --threads 2 --quiet || bad "2-thread run"
dump "$T/t2.db" | cmp -s - "$T/ref.txt" && ok "2 threads: the same rows and results" ||
    { bad "2 threads differ"; dump "$T/t2.db" | diff "$T/ref.txt" - | head -5; }

# 3. SIGKILL mid-run, then resume until done: the same store. Each run is killed right after
# it has recorded 1, 3, 5 more realizations (polled in the store), so the kills land
# mid-campaign, in the adaptive batches, however fast the machine is (a fixed delay let the
# whole run finish first on an idle machine).
ndone() { sqlite3 "$1" "SELECT count(*) FROM realizations WHERE status = 'done'" 2>/dev/null || echo 0; }
kill_resume() { # JOB DB: three runs killed mid-campaign, then one to the end; sets $kills
    kills=0
    for i in 1 2 3; do
        before=$(ndone "$2")
        "$M" run "$1" --db "$2" --threads 2 --quiet 2>/dev/null &
        pid=$!
        while kill -0 $pid 2>/dev/null && [ "$(ndone "$2")" -le $(( ${before:-0} + 2 * (i - 1) )) ]; do sleep 0.01; done
        if kill -9 $pid 2>/dev/null; then kills=$((kills + 1)); fi
        wait $pid 2>/dev/null
        echo "     kill $i after $(( $(ndone "$2") - ${before:-0} )) more done: $(counts "$2")"
    done
    "$M" run "$1" --db "$2" --threads 2 --quiet || bad "resume"
}
kill_resume "$T/a.yaml" "$T/k.db"
[ $kills -ge 2 ] && ok "killed $kills times mid-run, then resumed" || bad "only $kills runs were killed mid-run"
dump "$T/k.db" | cmp -s - "$T/ref.txt" && ok "after SIGKILLs and a resume: the same rows and results" ||
    { bad "killed store differs"; dump "$T/k.db" | diff "$T/ref.txt" - | head -5; }

# 4. status: the rule and each point
"$M" status --db "$T/ref.db" >"$T/st.out" || bad "status exit"
grep -q "adaptive: 2..12 realizations per point in batches of 2, until the relative standard error of the mean of G_G0 <= 0.2" "$T/st.out" &&
    grep -q "points: 3 met the rule, 0 reached max, 0 sampling, 0 batch due" "$T/st.out" &&
    grep -Eq "^ +8 +8  0.194 +met +W=16 .* f0=0.02 " "$T/st.out" &&
    grep -Eq "^ +2 +2  0 +met +W=16 .* f0=0 " "$T/st.out" &&
    ok "status: the rule, 3 met, n = 8 and rse 0.194 for f0 = 0.02" || { bad "status"; cat "$T/st.out"; }
[ "$(q "$T/ref.db" "SELECT adaptive, min, max, batch, target, quantity FROM campaign_rules")" = "1|2|12|2|0.2|G_G0" ] &&
    ok "the store keeps the rule with the campaign" || bad "campaign_rules"

# 5. a changed rule: the next run catches up (target 0.15, max 10: the noisy point grows to
# max), the store keeps the new rule, and the runs add nothing more
cp "$T/ref.db" "$T/r2.db"
sed 's/max: 12, target: 0.2/max: 10, target: 0.15/' "$T/a.yaml" >"$T/a2.yaml"
"$M" run "$T/a2.yaml" --db "$T/r2.db" --threads 2 --quiet || bad "changed rule run"
c=$(counts "$T/r2.db")
"$M" status --db "$T/r2.db" >"$T/st2.out"
[ "$c" = "0.0:2 0.004:2 0.02:10" ] && grep -q "2 met the rule, 1 reached max" "$T/st2.out" &&
    dump "$T/r2.db" | grep -F -x -f "$T/ref.txt" | cmp -s - "$T/ref.txt" &&
    ok "target 0.15, max 10: the noisy point grows to max (n $c), old results kept" ||
    { bad "changed rule: $c"; cat "$T/st2.out"; }
rse_table "$T/r2.db" 2 2 >"$T/rse2.txt"
[ -z "$(violations "$T/rse2.txt" 0.15 10)" ] && ok "SQL: the new rule holds" || bad "new rule violated"

# 6. idx keeps its seed: a fixed campaign of the noisy point has the same first 8 results
sed -e 's/^name: .*/name: fixed/' -e 's/^f0: .*/f0: 0.02/' \
    -e 's/^realizations: .*/realizations: 8/' "$T/a.yaml" >"$T/f.yaml"
"$M" run "$T/f.yaml" --db "$T/f.db" --threads 2 --quiet || bad "fixed run"
grep '^0.02|' "$T/ref.txt" >"$T/noisy.txt"
dump "$T/f.db" | cmp -s - "$T/noisy.txt" && ok "the fixed campaign of 8 realizations: the same 8 seeds and results" ||
    bad "fixed and adaptive differ"

# 7. shards in rounds: run both shards, merge them, bring the merge back into each shard;
# each run's catch-up adds the batches the merged results call for. Until nothing is due:
# then the merged store is the single run's.
round=0
while [ $round -lt 8 ]; do
    round=$((round + 1))
    for i in 1 2; do
        "$M" run "$T/a.yaml" --shard $i/2 --db "$T/s$i.db" --threads 1 --quiet || bad "shard $i round $round"
    done
    "$M" merge "$T/m.db" "$T/s1.db" "$T/s2.db" 2>"$T/merge$round.err" || bad "merge round $round"
    [ $round -eq 1 ] && "$M" summary --db "$T/s1.db" >"$T/sum_s1.out" # the other shard's rows pending
    for i in 1 2; do "$M" merge "$T/s$i.db" "$T/m.db" --quiet || bad "merge back $i"; done
    "$M" status --db "$T/m.db" >"$T/sm.out"
    echo "     round $round: $(counts "$T/m.db"); $(grep 'points:' "$T/sm.out")"
    grep -q " 0 sampling, 0 batch due" "$T/sm.out" && break
done
[ $round -eq 4 ] && ok "4 rounds of shards (n = 2, 4, 6, 8 for the noisy point)" || bad "$round rounds"
grep -q "every realization so far is done, but 1 points of an adaptive rule are due another batch" "$T/merge1.err" &&
    grep -q "every realization is done$" "$T/merge4.err" &&
    ok "merge says when a batch is due (rounds 1..3) and when none is (round 4)" ||
    { bad "merge messages"; cat "$T/merge1.err" "$T/merge4.err"; }
grep -Eq " sampling *$" "$T/sum_s1.out" && ! grep -q "(inf)" "$T/sum_s1.out" &&
    ok "summary of a shard mid-campaign: 'sampling', no error yet (as status's '-')" ||
    { bad "summary mid-campaign"; cat "$T/sum_s1.out"; }
dump "$T/m.db" | cmp -s - "$T/ref.txt" && ok "merged shards: the same rows and results as one run" ||
    { bad "merged shards differ"; dump "$T/m.db" | diff "$T/ref.txt" - | head -5; }

# 8. failures: a point whose realizations fail in the majority gets no more batches (it
# would grow to max on failures), one with a minority of failures grows as before. The
# iteration cap (fallback none, so newton does not continue them) makes failures that repeat:
# at 20 every active realization fails, at 250 those over 250 iterations do (4 of 12, counted
# relaxing to ftol: g_rtol 0).
sed -e 's/^name: adaptive/name: afail/' -e 's/^f0: .*/f0: [0, 0.02]/' \
    -e 's/^relax: .*/relax: {method: newton, max_iter: 20, fallback: none, g_rtol: 0}/' "$T/a.yaml" >"$T/af.yaml"
"$M" run "$T/af.yaml" --db "$T/af.db" --threads 2 --quiet 2>/dev/null
"$M" status --db "$T/af.db" >"$T/saf.out"
c=$(counts "$T/af.db")
[ "$c" = "0.0:2 0.02:2" ] && [ "$(q "$T/af.db" "SELECT count(*) FROM realizations WHERE status = 'failed'")" = 2 ] &&
    grep -Eq "^ +2 +0  - +failing +W=16 .* f0=0.02 " "$T/saf.out" && grep -q "^  1 failing: more than half" "$T/saf.out" &&
    ok "all of a point's realizations fail (iteration cap 20): it stops at min (n $c), status 'failing'" ||
    { bad "failing point: $c"; cat "$T/saf.out"; }
sed 's/max_iter: 20/max_iter: 250/' "$T/af.yaml" >"$T/am.yaml"
"$M" run "$T/am.yaml" --db "$T/am.db" --threads 2 --quiet 2>/dev/null
c=$(counts "$T/am.db")
nf=$(q "$T/am.db" "SELECT count(*) FROM realizations WHERE status = 'failed'")
[ "$c" = "0.0:2 0.02:12" ] && [ "$nf" = 4 ] && "$M" status --db "$T/am.db" | grep -q "1 reached max" &&
    ok "a minority of failures (cap 250: $nf of 12 failed): the point grows to max as before (n $c)" ||
    bad "minority of failures: $c, $nf failed"
rse_table "$T/af.db" 2 2 >"$T/rsef.txt"
rse_table "$T/am.db" 2 2 >>"$T/rsef.txt"
[ "$(wc -l <"$T/rsef.txt")" -eq 9 ] && [ -z "$(violations "$T/rsef.txt" 0.2 12)" ] &&
    ok "SQL: with failures too, each batch was due and each stop was met, max or failing" ||
    { bad "rule violated with failures"; cat "$T/rsef.txt"; violations "$T/rsef.txt" 0.2 12; }

# 9. a rule without a target tops every point up to min done realizations: a failed one is
# replaced by the next seed (the cap of 250 again: some of f0 = 0.02's realizations fail).
# The campaign first runs with a fixed count of 4, then its rule changes to the top-up (as
# the paper jobs' did), so the next run's catch-up adds the replacements.
sed 's/^realizations: .*/realizations: 4/' "$T/am.yaml" >"$T/ad4.yaml"
sed 's/^realizations: .*/realizations: {min: 4, max: 8}/' "$T/am.yaml" >"$T/ad.yaml"
"$M" run "$T/ad4.yaml" --db "$T/ad.db" --threads 2 --quiet 2>/dev/null
"$M" run "$T/ad.yaml" --db "$T/ad.db" --threads 2 --quiet 2>/dev/null
"$M" status --db "$T/ad.db" >"$T/sad.out"
# per point: n, done, and n as the rule must make it (the idx after the 4th done one, or max)
exp=$(q "$T/ad.db" "SELECT p.f0, count(*), total(r.status = 'done'), coalesce((SELECT d.idx + 1
    FROM realizations d WHERE d.point_id = p.id AND d.status = 'done' ORDER BY d.idx LIMIT 1
    OFFSET 3), 8) FROM points p JOIN realizations r ON r.point_id = p.id GROUP BY p.id ORDER BY p.f0")
nf=$(q "$T/ad.db" "SELECT count(*) FROM realizations WHERE status = 'failed'")
echo "$exp" | sed 's/^/     f0|n|done|n by the rule: /'
[ "$nf" -ge 1 ] && [ -z "$(echo "$exp" | awk -F'|' '$2 != $4 || ($3 != 4 && $2 != 8)')" ] &&
    grep -q "until 4 are done (a failed realization is replaced by the next seed)" "$T/sad.out" &&
    grep -q "points: 2 met the rule" "$T/sad.out" && grep -q "batches of 1, until 4 are done" "$T/sad.out" &&
    grep -Eq "^ +[5-8] +4  - +met +W=16 .* f0=0.02 " "$T/sad.out" &&
    ok "no target: each point ends at 4 done, $nf failed ones replaced by the next seeds" ||
    { bad "no-target rule"; cat "$T/sad.out"; }
[ "$(q "$T/ad.db" "SELECT adaptive, min, max, batch, quote(target), quote(quantity) FROM campaign_rules")" = "1|4|8|1|NULL|NULL" ] &&
    ok "the store keeps the top-up rule: no target, no quantity" || bad "campaign_rules of the top-up"
# its default quantity (G) is not needed: a top-up counts rows, so any measurement will do
sed -e 's/^realizations: .*/realizations: {min: 2, max: 3}/' -e 's/^measure: .*//' "$T/a.yaml" >"$T/ar.yaml"
echo 'measure: [nonaffine]' >>"$T/ar.yaml"
"$M" validate "$T/ar.yaml" >/dev/null 2>"$T/ar.err" && ok "a top-up rule with measure: [nonaffine] validates" ||
    { bad "top-up rule with nonaffine"; cat "$T/ar.err"; }
rse_table "$T/ad.db" 4 1 >"$T/rsed.txt"
[ -z "$(violations "$T/rsed.txt" 1e308 8 4)" ] && ok "SQL: every batch of the no-target rule was due" ||
    { bad "no-target rule violated"; cat "$T/rsed.txt"; violations "$T/rsed.txt" 1e308 8 4; }

# 10. a grouped rule: the points that differ only in motor_span grow together, so a paired
# comparison keeps every network. At f0 = 0.004 alone the segment point stops at 2 and the
# strand point grows to 8; grouped both get idx 0 .. 7, the same on 1 and 2 threads and after
# SIGKILLs and a resume.
sed -e 's/^name: adaptive/name: grouped/' -e 's/^f0: .*/f0: 0.004/' -e 's/max: 12/max: 8/' \
    -e '/^motor_span:/d' "$T/a.yaml" >"$T/g0.yaml"
echo 'motor_span: [segment, strand]' >>"$T/g0.yaml"
sed 's/of: G_G0}/of: G_G0, group: [motor_span]}/' "$T/g0.yaml" >"$T/g.yaml"
spans() { q "$1" "SELECT group_concat(motor_span || ':' || ids, ' ') FROM (SELECT p.motor_span,
    group_concat(r.idx, ',') AS ids FROM points p JOIN (SELECT * FROM realizations ORDER BY idx) r
    ON r.point_id = p.id GROUP BY p.id ORDER BY p.motor_span)"; }
"$M" run "$T/g0.yaml" --db "$T/g0.db" --threads 1 --quiet || bad "ungrouped run"
"$M" run "$T/g.yaml" --db "$T/g1.db" --threads 1 --quiet || bad "grouped run"
"$M" run "$T/g.yaml" --db "$T/g2.db" --threads 2 --quiet || bad "grouped run, 2 threads"
kill_resume "$T/g.yaml" "$T/gk.db"
[ "$(spans "$T/g0.db")" = "segment:0,1 strand:0,1,2,3,4,5,6,7" ] &&
    [ "$(spans "$T/g1.db")" = "segment:0,1,2,3,4,5,6,7 strand:0,1,2,3,4,5,6,7" ] &&
    ok "group: [motor_span]: both spans get idx 0..7 (alone: $(spans "$T/g0.db"))" ||
    bad "grouped: $(spans "$T/g1.db"), alone: $(spans "$T/g0.db")"
dump "$T/g1.db" >"$T/g1.txt"
dump "$T/g2.db" | cmp -s - "$T/g1.txt" && dump "$T/gk.db" | cmp -s - "$T/g1.txt" && [ $kills -ge 2 ] &&
    ok "grouped: the same rows and results on 1 and 2 threads and after $kills SIGKILLs" ||
    { bad "grouped stores differ (kills $kills)"; dump "$T/gk.db" | diff "$T/g1.txt" - | head -5; }

# 11. a budget too small, then the job with a larger one: the first run fails every
# realization on its iteration cap (exit 3, 'failing': no batch); the second retries them on
# the same points before it decides any batch, so the store is that of a run with the larger
# budget from the start
sed -i 's/^relax: {method: newton}$/relax: {method: newton, max_iter: 2}/' "$T/g.yaml"
"$M" run "$T/g.yaml" --db "$T/gr.db" --threads 2 --quiet 2>/dev/null
rc=$?
sed -i 's/max_iter: 2}/max_iter: 5000}/' "$T/g.yaml"
"$M" run "$T/g.yaml" --db "$T/gr.db" --threads 2 --quiet 2>/dev/null
rc2=$?
[ $rc -eq 3 ] && [ $rc2 -eq 0 ] && dump "$T/gr.db" | cmp -s - "$T/g1.txt" &&
    [ "$(q "$T/gr.db" "SELECT count(*) FROM attempts WHERE status = 'failed' AND failure = 'repeats' AND relax ->> '$.max_iter' = 2")" = 4 ] &&
    ok "max_iter 2 (exit 3, 4 failed), then 5000 (exit 0): the store of the larger budget alone" ||
    { bad "retry with a larger budget: exit $rc then $rc2"; dump "$T/gr.db" | diff "$T/g1.txt" - | head -5; }

[ $fails -eq 0 ] && echo "check_adaptive: all ok" || echo "check_adaptive: $fails failed"
[ $fails -eq 0 ]
