#!/bin/sh
# check_grule.sh - the stopping rule on G in a campaign (relax.g_rtol), with $MOTORNET from the
# repository root: every done realization records what ended its main relaxation
# (realizations.stop_rule 'ftol' or 'G') and the tolerance it reached (stop_ftol: ftol, or a
# rung 1e-6, 1e-7, 1e-8 of the ladder above it), the same as `realize --json` of the same seed
# prints; a rung stopped by 'G' leaves results.max_force within it; relax.g_rtol: 0 records
# 'ftol' at ftol for every row; a bad g_rtol is refused naming the key. A store of schema
# version 8 (before the columns) opens, keeps its rows (NULL rule: they relaxed to ftol) and
# resumes: only the new realizations run and record their rule.
set -u
check_name=check_grule
. tests/lib.sh
# W = 16 folding dipoles, both spans: 2 x 3 realizations, f0 = 0.02 (some stop by G, measured)
cat >"$T/g.yaml" <<'YAML'
name: g
W: 16
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: [segment, strand]
realizations: 3
measure: linear
relax: {g_rtol: 1e-4}
YAML
"$M" run "$T/g.yaml" --db "$T/g.db" --quiet >"$T/run.out" 2>&1 || bad "run: $(cat "$T/run.out")"
rows=$(q "$T/g.db" "SELECT count(*) FROM realizations WHERE status = 'done' AND (stop_rule = 'ftol' AND stop_ftol = 1e-9 OR stop_rule = 'G' AND stop_ftol IN (1e-6, 1e-7, 1e-8))")
nG=$(q "$T/g.db" "SELECT count(*) FROM realizations r JOIN results s ON s.realization_id = r.id WHERE r.stop_rule = 'G' AND s.max_force <= r.stop_ftol")
[ "$rows" = 6 ] && [ "$nG" -ge 1 ] &&
    ok "6 rows record their rule and tolerance, $nG stopped by G within their rung" ||
    bad "stop_rule: $rows of 6 recorded, $nG by G: $(q "$T/g.db" "SELECT stop_rule, stop_ftol FROM realizations")"
# the store's rule and tolerance are realize's for the same seed (exact doubles)
q "$T/g.db" "SELECT r.id, p.motor_span, r.seed FROM realizations r JOIN points p ON p.id = r.point_id WHERE p.rho_m > 0 ORDER BY r.id" |
    tr '|' ' ' >"$T/seeds.txt"
while read -r id span seed; do
    "$M" realize --W 16 --kappa 1e-3 --rho-m 0.061 --f0 0.02 --motor-span "$span" --seed "$seed" \
        --g-rtol 1e-4 --json >"$T/r$id.json" 2>>"$T/realize.err"
done <"$T/seeds.txt"
python3 - "$T" >"$T/cmp.out" 2>&1 <<'PY'
import json, sqlite3, sys
t = sys.argv[1]
rows = sqlite3.connect(t + "/g.db").execute(
    "SELECT r.id, r.stop_rule, r.stop_ftol, s.G FROM realizations r JOIN points p ON "
    "p.id = r.point_id JOIN results s ON s.realization_id = r.id WHERE p.rho_m > 0").fetchall()
bad = [(i, rule, tol, G) for i, rule, tol, G in rows
       if (lambda a: (a["stop_rule"], a["stop_ftol"], a["G"]))(json.load(open("%s/r%d.json" % (t, i))))
       != (rule, tol, G)]
print(len(rows), "rows;", "differ:", bad)
sys.exit(1 if bad or len(rows) != 6 else 0)
PY
[ $? -eq 0 ] && ok "realize --json prints the store's stop_rule, stop_ftol and G for the same seeds" ||
    bad "store against realize: $(cat "$T/cmp.out" "$T/realize.err")"
# the rule off: every row at ftol
sed -e 's/^name: g/name: g0/' -e 's/g_rtol: 1e-4/g_rtol: 0/' "$T/g.yaml" >"$T/g0.yaml"
"$M" run "$T/g0.yaml" --db "$T/g0.db" --quiet >"$T/run0.out" 2>&1 || bad "run g_rtol 0: $(cat "$T/run0.out")"
[ "$(q "$T/g0.db" "SELECT group_concat(DISTINCT stop_rule || ' ' || stop_ftol) FROM realizations WHERE status = 'done'")" = "ftol 1.0e-09" ] &&
    ok "g_rtol: 0 records ftol at 1e-9 for every row" ||
    bad "g_rtol 0: $(q "$T/g0.db" "SELECT stop_rule, stop_ftol FROM realizations")"
sed 's/g_rtol: 1e-4/g_rtol: 1.5/' "$T/g.yaml" >"$T/bad.yaml"
"$M" validate "$T/bad.yaml" >"$T/bad.out" 2>&1
[ $? -eq 2 ] && grep -q "bad.yaml:9:[0-9]*: g_rtol: 1.5 is out of range (0 <= g_rtol < 1; 0: off)" "$T/bad.out" &&
    ok "relax.g_rtol: 1.5 refused: $(cat "$T/bad.out")" || bad "g_rtol 1.5: $(cat "$T/bad.out")"
# a store of version 8: the columns dropped, as it was; it opens, keeps its rows and resumes
cp "$T/g.db" "$T/old.db"
q "$T/old.db" "ALTER TABLE realizations DROP COLUMN stop_rule; ALTER TABLE realizations DROP COLUMN stop_ftol; PRAGMA user_version = 8;"
before=$(q "$T/old.db" "SELECT group_concat(id || ':' || iterations || ':' || finished, ' ') FROM realizations")
sed 's/^realizations: 3/realizations: 4/' "$T/g.yaml" >"$T/g4.yaml"
"$M" run "$T/g4.yaml" --db "$T/old.db" --quiet >"$T/run4.out" 2>&1 || bad "resume the old store: $(cat "$T/run4.out")"
[ "$(q "$T/old.db" "PRAGMA user_version")" -ge 9 ] &&
    [ "$(q "$T/old.db" "SELECT group_concat(id || ':' || iterations || ':' || finished, ' ') FROM realizations WHERE idx < 3")" = "$before" ] &&
    [ "$(q "$T/old.db" "SELECT count(*) FROM realizations WHERE idx < 3 AND stop_rule IS NULL AND stop_ftol IS NULL")" = 6 ] &&
    [ "$(q "$T/old.db" "SELECT count(*) FROM realizations WHERE idx = 3 AND status = 'done' AND stop_rule IN ('ftol', 'G') AND stop_ftol > 0")" = 2 ] &&
    ok "a version-8 store migrates, keeps its 6 rows (rule NULL) and runs only the 2 new ones, with their rule" ||
    bad "old store: $(q "$T/old.db" "SELECT idx, status, stop_rule, stop_ftol FROM realizations")"

[ $fails -eq 0 ] && echo "check_grule: all ok" || echo "check_grule: $fails failed"
exit $((fails > 0))
