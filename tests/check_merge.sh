#!/bin/sh
# check_merge.sh - shards and merge end to end, with $MOTORNET (the binary under test): the
# merge of the 4 complete shards of a campaign equals the single-machine run (same results,
# same counts); a shard killed with SIGKILL mid-run merges what it has done and `status` shows
# the rest missing, and once resumed and merged again the result is complete, once; merging
# twice or overlapping shards changes nothing; a shard of the same campaign with another
# seed or job hash, another schema version or a non-motornet file is refused with exit 2 and
# the target left byte-identical;
# a shard of another campaign merges beside the target's; bad --shard values exit 2;
# tools/slurm/submit.sh --dry-run writes nothing and empty shards are refused. Run from the
# repository root.
set -u
check_name=check_merge
. tests/lib.sh

cat >"$T/c.yaml" <<'YAML'
name: shards
W: [8, 10]
kappa: [1e-3, 1e-2]
rho_M: [0, 0.1]
f0: 0.01
realizations: 4
seed: 5
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.3, steps: 3}
YAML
N=32 # 8 points x 4 realizations

# The row counts of each table and the points' canonical texts (dump, lib.sh, has the rows).
counts() {
    q "$1" "SELECT (SELECT count(*) FROM campaigns), (SELECT count(*) FROM submissions),
        (SELECT count(*) FROM points), (SELECT count(*) FROM realizations),
        (SELECT count(*) FROM realizations WHERE status = 'done'), (SELECT count(*) FROM results),
        (SELECT count(*) FROM curves), (SELECT group_concat(canonical, '/') FROM
        (SELECT canonical FROM points ORDER BY hash))"
}

# 1. the single-machine reference and the 4 shards
"$M" run "$T/c.yaml" --db "$T/ref.db" --threads 2 --quiet || bad "reference run"
dump "$T/ref.db" >"$T/ref.txt"
[ "$(q "$T/ref.db" "SELECT count(*) FROM results")" = $N ] && ok "reference: $N results" || bad "reference count"
total=0
for i in 1 2 3 4; do
    "$M" run "$T/c.yaml" --shard $i/4 --db "$T/s$i.db" --threads 2 --quiet || bad "shard $i exit"
    n=$(q "$T/s$i.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
    all=$(q "$T/s$i.db" "SELECT count(*) FROM realizations")
    [ "$all" = $N ] || bad "shard $i holds $all realizations, not the whole grid"
    echo "     shard $i/4: $n done of $all"
    total=$((total + n))
done
[ $total = $N ] && ok "the 4 shards ran $N realizations in all" || bad "shards ran $total, not $N"

# 2. merge of the complete shards equals the single-machine run
"$M" merge "$T/m.db" "$T/s1.db" "$T/s2.db" "$T/s3.db" "$T/s4.db" 2>"$T/m.err" || { bad "merge exit"; cat "$T/m.err"; }
dump "$T/m.db" >"$T/m.txt"
cmp -s "$T/ref.txt" "$T/m.txt" && ok "merged results identical to the single-machine run" ||
    { bad "merged results differ"; diff "$T/ref.txt" "$T/m.txt" | head -5; }
[ "$(counts "$T/m.db")" = "$(counts "$T/ref.db")" ] && ok "same counts: $(counts "$T/m.db" | cut -d'|' -f1-7)" ||
    bad "counts $(counts "$T/m.db" | cut -c1-60) != $(counts "$T/ref.db" | cut -c1-60)"
grep -q "every realization is done" "$T/m.err" && ok "merge reports every realization done" || bad "merge report"

# 3. merging twice, overlapping shards and the whole reference as a shard change nothing
sum0=$(q "$T/m.db" ".sha3sum")
"$M" merge "$T/m.db" "$T/s2.db" "$T/s1.db" "$T/s2.db" "$T/s4.db" "$T/s3.db" --quiet || bad "second merge exit"
"$M" merge "$T/m.db" "$T/ref.db" --quiet || bad "merge of the reference exit"
[ "$(q "$T/m.db" ".sha3sum")" = "$sum0" ] && ok "merging again (overlapping, reordered, a superset) changes nothing" ||
    { bad "the second merge changed the database"; counts "$T/m.db"; }
[ "$(q "$T/m.db" "SELECT count(*) FROM (SELECT point_id, idx FROM realizations GROUP BY 1, 2 HAVING count(*) > 1)")" = 0 ] &&
    ok "each (point, idx) once" || bad "duplicate realizations"

# 4. a shard killed mid-run, merged; then resumed and merged again
"$M" run "$T/c.yaml" --shard 3/4 --db "$T/k3.db" --threads 1 --quiet 2>/dev/null &
pid=$!
n=0; tries=0
while [ $tries -lt 600 ]; do
    n=$(q "$T/k3.db" "SELECT count(*) FROM realizations WHERE status = 'done'" 2>/dev/null || echo 0)
    [ "${n:-0}" -ge 2 ] && break
    sleep 0.05; tries=$((tries + 1))
done
kill -9 $pid 2>/dev/null && killed=1 || killed=0
wait $pid 2>/dev/null
s3=$(q "$T/s3.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
k3=$(q "$T/k3.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
run3=$(q "$T/k3.db" "SELECT count(*) FROM realizations WHERE status = 'running'")
[ $killed = 1 ] && [ "$k3" -ge 2 ] && [ "$k3" -lt "$s3" ] &&
    ok "shard 3/4 killed with $k3 of $s3 done ($run3 left 'running')" || bad "kill: killed=$killed, $k3 of $s3 done"
"$M" merge "$T/p.db" "$T/s1.db" "$T/s2.db" "$T/k3.db" "$T/s4.db" 2>"$T/p.err" || bad "partial merge exit"
want=$((N - s3 + k3))
[ "$(q "$T/p.db" "SELECT count(*) FROM realizations WHERE status = 'done'")|$(q "$T/p.db" "SELECT count(*) FROM results")" = "$want|$want" ] &&
    ok "the partial merge has the $want done realizations" || bad "partial merge: $(counts "$T/p.db" | cut -c1-40)"
grep -q "$((N - want)) realizations are not done" "$T/p.err" && ok "merge says $((N - want)) are missing" || { bad "merge report"; cat "$T/p.err"; }
"$M" status --db "$T/p.db" >"$T/p.status"
grep -q "$N realizations: $want done, 0 failed, $((N - want)) pending, 0 running" "$T/p.status" &&
    ok "status on the merge: $want done, $((N - want)) pending" || { bad "status"; cat "$T/p.status"; }
"$M" run "$T/c.yaml" --shard 3/4 --db "$T/k3.db" --threads 2 --quiet || bad "resume of shard 3"
"$M" merge "$T/p.db" "$T/k3.db" --quiet || bad "merge of the resumed shard"
dump "$T/p.db" >"$T/p.txt"
cmp -s "$T/ref.txt" "$T/p.txt" && ok "killed, merged, resumed, merged again: identical to the single-machine run" ||
    { bad "resumed merge differs"; diff "$T/ref.txt" "$T/p.txt" | head -5; }
[ "$(counts "$T/p.db")" = "$(counts "$T/ref.db")" ] && ok "and the same counts (each result once)" || bad "counts after resume"

# 5. refused: nothing written, the target byte-identical, exit 2, a clear message
cp "$T/m.db" "$T/m.before"
refuse() { # name, expected message part, shard file
    "$M" merge "$T/m.db" "$T/s1.db" "$3" >"$T/r.out" 2>"$T/r.err"
    rc=$?
    if [ $rc = 2 ] && grep -q -- "$2" "$T/r.err" && grep -q "nothing merged" "$T/r.err" &&
        cmp -s "$T/m.db" "$T/m.before"; then ok "refused $1: $(head -1 "$T/r.err" | sed "s|$T/||g")"
    else bad "$1: exit $rc, $(cat "$T/r.err")"; fi
}
sed 's/seed: 5/seed: 6/' "$T/c.yaml" >"$T/seed.yaml"
"$M" run "$T/seed.yaml" --shard 1/32 --db "$T/f_seed.db" --threads 2 --quiet
refuse "another seed" "a shard of another campaign: campaign 'shards' has seed 6" "$T/f_seed.db"
sed 's/realizations: 4/realizations: 5/' "$T/c.yaml" >"$T/grown.yaml"
"$M" run "$T/grown.yaml" --shard 1/32 --db "$T/f_hash.db" --threads 2 --quiet
refuse "another job hash" "has job hash" "$T/f_hash.db"
cp "$T/s2.db" "$T/f_old.db"; q "$T/f_old.db" "PRAGMA user_version = 1" >/dev/null
refuse "an older schema version" "schema version 1, but this motornet writes version" "$T/f_old.db"
cp "$T/s2.db" "$T/f_new.db"; q "$T/f_new.db" "PRAGMA user_version = 99" >/dev/null
refuse "a newer schema version" "schema version 99 is newer" "$T/f_new.db"
q "$T/f_app.db" "CREATE TABLE t (x); INSERT INTO t VALUES (1)"
refuse "another application's SQLite file" "not a motornet store" "$T/f_app.db"
echo "hello" >"$T/f_text.db"
refuse "a text file" "not a SQLite database" "$T/f_text.db"
refuse "a missing file" "No such file" "$T/absent.db"
refuse "the target itself" "is the target itself" "$T/m.db"
"$M" merge "$T/new.db" "$T/f_text.db" 2>/dev/null
[ $? = 2 ] && [ ! -e "$T/new.db" ] && ok "a refused merge into a new target creates nothing" || bad "new target created"
"$M" merge "$T/m.db" "$T/f_hash.db" --extend --quiet && [ "$(q "$T/m.db" "SELECT count(*) FROM realizations")" = 40 ] &&
    [ "$(q "$T/m.db" "SELECT count(*) FROM results")" = $((N + $(q "$T/f_hash.db" "SELECT count(*) FROM results WHERE realization_id IN (SELECT id FROM realizations WHERE idx = 4)"))) ] &&
    ok "--extend merges a grown grid of the same campaign (40 realizations)" || bad "--extend"

# a shard of another campaign comes in beside the target's campaign, which it leaves alone
sed 's/name: shards/name: other/' "$T/c.yaml" >"$T/other.yaml"
"$M" run "$T/other.yaml" --shard 1/4 --db "$T/f_name.db" --threads 2 --quiet
per_campaign="SELECT c.name, count(*), sum(r.status = 'done'), (SELECT count(*) FROM results s JOIN realizations r2 ON r2.id = s.realization_id JOIN points p2 ON p2.id = r2.point_id WHERE p2.campaign_id = c.id) FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id GROUP BY c.name ORDER BY c.name"
before=$(q "$T/m.db" "$per_campaign")
other_done=$(q "$T/f_name.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
"$M" merge "$T/m.db" "$T/f_name.db" --quiet
rc=$?
[ $rc = 0 ] && [ "$(q "$T/m.db" "$per_campaign")" = "other|$N|$other_done|$other_done
$before" ] && ok "a shard of another campaign merges beside the store's own (other: $other_done of $N done; shards unchanged)" ||
    bad "another campaign: exit $rc, $(q "$T/m.db" "$per_campaign" | tr '\n' ' ')"

# 6. bad --shard values
for v in 0/4 5/4 x 4 1/0 2/; do
    "$M" run "$T/c.yaml" --shard "$v" --db "$T/bad.db" >/dev/null 2>"$T/bad.err"
    rc=$?
    if [ $rc = 2 ] && grep -q -- "--shard" "$T/bad.err" && [ ! -e "$T/bad.db" ]; then :; else bad "--shard $v: exit $rc"; fi
done
ok "--shard 0/4 5/4 x 4 1/0 2/ refused (exit 2), e.g. '$(cat "$T/bad.err")'"

# a shard's plan states the grid's total and the shard's share apart
"$M" run "$T/c.yaml" --shard 1/4 --db "$T/plan.db" --threads 2 >/dev/null 2>"$T/plan.err"
share=$(q "$T/plan.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
grep -q "^campaign 'shards' in .*: 8 points x 4 realizations = $N (8 new points" "$T/plan.err" &&
    grep -q "^shard 1/4: its share is $share of the $N realizations of the grid" "$T/plan.err" &&
    ok "a shard's plan: 8 points x 4 realizations = $N, its share $share" ||
    { bad "shard plan"; head -3 "$T/plan.err"; }

# 7. tools/slurm/submit.sh: a dry run writes nothing (so a second one with another --shards is
# not refused), and --shards that leave shards empty (40 for 32 realizations) are refused
out=$(MOTORNET=$M sh tools/slurm/submit.sh "$T/c.yaml" --shards 4 --dir "$T/dry" --dry-run 2>&1) &&
    MOTORNET=$M sh tools/slurm/submit.sh "$T/c.yaml" --shards 2 --dir "$T/dry" --dry-run >/dev/null 2>&1 &&
    [ ! -e "$T/dry" ] && echo "$out" | grep -q "^#SBATCH --array=1-4" &&
    echo "$out" | grep -q "^dry run (nothing written): sbatch --parsable --array=1-4 " &&
    ok "submit.sh --dry-run prints the script and writes nothing (a second with --shards 2 too)" ||
    { bad "dry run: $(echo "$out" | tail -2)"; ls -R "$T/dry" 2>/dev/null; }
MOTORNET=$M sh tools/slurm/submit.sh "$T/c.yaml" --shards 40 --dir "$T/dry" --dry-run >"$T/e.out" 2>"$T/e.err"
rc=$?
[ $rc = 2 ] && grep -q "warning: 19 of the 40 shards get no realization" "$T/e.out" &&
    grep -q "submit.sh: --shards 40 leaves shards without a realization" "$T/e.err" && [ ! -e "$T/dry" ] &&
    ok "submit.sh --shards 40 for 32 realizations: refused (exit 2), 19 shards would be empty" ||
    { bad "--shards 40: exit $rc"; cat "$T/e.out" "$T/e.err" | tail -4; }

echo "$fails failed"
[ $fails -eq 0 ]
