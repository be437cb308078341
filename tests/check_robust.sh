#!/bin/sh
# check_robust.sh - the robust ratio statistics on a small store made here with $MOTORNET (W = 8,
# dipole motors, two points of 5 and 4 realizations, so an odd and an even median): the views
# realization_ratio and ratio_summary give the paired ratios G/G0 and Gamma/Gamma0, their
# mean, median and exp(mean ln) equal to a direct computation from results (Python's statistics
# and math, to 1e-12 relative); tools/robust_ratio.py's bootstrap interval contains the median,
# its output is the same bytes twice and on a copy of the store without the views (an older
# schema: the tool adds them as temporary views);
# the bootstrap of equal values is that value and a fixed seed gives fixed bytes (two intervals
# pinned here, computed with Python 3.11); an unknown campaign exits 2. Run from the repository root.
set -u
check_name=check_robust
. tests/lib.sh
PY=${PYTHON:-/usr/bin/python3}
cat >"$T/a.yaml" <<'YAML'
name: ra
W: 8
Q: 0.25
kappa: 1e-3
rho_M: 0.1
f0: [0.005, 0.02]
realizations: 5
seed: 3
measure: [linear, nonaffine]
YAML
sed -e 's/^name: ra/name: rb/' -e 's/^realizations: 5/realizations: 4/' -e 's/^f0: .*/f0: 0.02/' \
    "$T/a.yaml" >"$T/b.yaml"
D=$T/r.db
for j in a b; do
    "$M" run "$T/$j.yaml" --db "$D" --threads 2 --quiet 2>"$T/run.err" ||
        bad "run $j.yaml: $(cat "$T/run.err")"
done

# the views against a direct computation from results
if "$PY" - "$D" >"$T/direct.out" 2>&1 <<'PY'

import math, sqlite3, statistics, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("""SELECT r.point_id, s.G / s.G0, s.Gamma / s.Gamma0 FROM realizations r
    JOIN results s ON s.realization_id = r.id JOIN points p ON p.id = r.point_id
    WHERE r.status = 'done' AND coalesce(s.shear_unstable, 0) = 0 AND p.rho_m > 0""").fetchall()
pts = sorted({p for p, _, _ in rows})
close = lambda a, b: abs(a - b) <= 1e-12 * abs(b)
bad = 0
for p in pts:
    v = db.execute("SELECT n_G, G_G0_mean, G_G0_median, G_G0_geo, n_Gamma, Gamma_Gamma0_mean, "
                   "Gamma_Gamma0_median, Gamma_Gamma0_geo FROM ratio_summary WHERE point_id = ?",
                   (p,)).fetchone()
    for k, off in ((1, 0), (2, 4)):
        x = [r[k] for r in rows if r[0] == p]
        want = (len(x), statistics.fmean(x), statistics.median(x),
                math.exp(statistics.fmean(math.log(t) for t in x)))
        got = v[off:off + 4]
        if got[0] != want[0] or not all(close(a, b) for a, b in zip(got[1:], want[1:])):
            print(f"point {p} ratio {k}: view {got} direct {want}")
            bad += 1
ns = sorted(v for (v,) in db.execute("SELECT n_Gamma FROM ratio_summary"))
print(f"{len(pts)} points, n = {ns}")
sys.exit(1 if bad or ns != [4, 5, 5] else 0)
PY
then ok "ratio_summary: n, mean, median, exp(mean ln) of both ratios equal a direct computation ($(cat "$T/direct.out"))"
else bad "ratio_summary against the direct computation: $(cat "$T/direct.out")"; fi

# the tool: the interval holds the median, the same bytes twice and on a store without the views
rr() { "$PY" tools/robust_ratio.py "$@"; }
rr --db "$D" ra >"$T/ra1.out" 2>"$T/ra.err" && rr --db "$D" ra >"$T/ra2.out" &&
    cmp -s "$T/ra1.out" "$T/ra2.out" && [ "$(grep -c "  median " "$T/ra1.out")" = 4 ] &&
    ok "robust_ratio.py: 4 lines (2 points x 2 ratios), the same bytes twice" ||
    bad "robust_ratio.py twice: $(cat "$T/ra.err" "$T/ra1.out")"
awk '/^#/ { next } { for (i = 1; i <= NF; i++) if ($i == "median") { m = $(i + 1); lo = substr($(i + 2), 2);
       hi = $(i + 3); sub(/]/, "", hi); k++; if (!(lo + 0 <= m + 0 && m + 0 <= hi + 0 && lo < hi)) b++ } }
     END { exit !(k == 4 && b == 0) }' "$T/ra1.out" &&
    ok "every bootstrap interval contains its median" || bad "interval without its median: $(cat "$T/ra1.out")"
cp "$D" "$T/old.db"
q "$T/old.db" "DROP VIEW ratio_summary; DROP VIEW realization_ratio; PRAGMA user_version = 6;"
rr --db "$T/old.db" ra >"$T/old.out" 2>&1 && cmp -s "$T/ra1.out" "$T/old.out" &&
    ok "a store without the views (version 6) prints the same bytes, read-only" ||
    bad "store without the views: $(diff "$T/ra1.out" "$T/old.out" | head -5)"
[ "$(q "$T/old.db" "SELECT count(*) FROM sqlite_schema WHERE name = 'ratio_summary'")" = 0 ] ||
    bad "robust_ratio.py wrote its views into the store"
rr --db "$D" nosuch >/dev/null 2>"$T/nosuch.err"
[ $? -eq 2 ] && grep -q "no campaign 'nosuch'" "$T/nosuch.err" && ok "unknown campaign: exit 2" ||
    bad "unknown campaign: $(cat "$T/nosuch.err")"

# the bootstrap itself: equal values give that value; a fixed seed gives a fixed interval
PYTHONPATH=src/python "$PY" -c '
from motornet.robust import bootstrap_median_interval as b, median
assert b([0.7] * 6) == (0.7, 0.7)
x = [0.28, 0.46, 0.37, 1.32, 0.46, 2.86, 2.43, 0.24]
lo, hi = b(x)
assert lo <= median(x) == 0.46 <= hi, (lo, hi)
assert median([3, 1, 2]) == 2 and median([4, 1, 3, 2]) == 2.5
y = [1 / (k + 1.5) for k in range(10)]
assert b(y) == (0.11764705882352941, 0.3111111111111111), b(y)
assert b(y, level=0.5, resamples=999, seed=12345) == (0.14358974358974358, 0.20202020202020202)
' 2>"$T/py.err" && ok "bootstrap: equal values give the value, medians of odd and even n, fixed intervals at fixed seeds (any machine)" ||
    bad "robust.py: $(cat "$T/py.err")"

[ $fails -eq 0 ] && echo "check_robust: all ok" || echo "check_robust: $fails failed"
exit $((fails > 0))
