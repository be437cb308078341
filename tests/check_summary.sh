#!/bin/sh
# check_summary.sh - what the store says about its points, with $MOTORNET: a realization
# unstable to shear (G < 0, W = 16 dipole f0 = 0.02 seed 1 idx 4) is marked, counted in
# n_unstable and left out of point_summary's means (equal to a direct average over the G >= 0
# rows), and run, status and summary say so; a rerun with another measure announces its twin
# points (naming a stored one) and point_summary.settings tells them apart, a value within 1 %
# of a stored one is warned of; the motor-free twin's G0 and Gamma0 equal the
# passive point's G and Gamma on the same network; `summary` prints NULL standard errors as
# '-', keeps its columns aligned for any value, and --csv gives the exact numbers; summary,
# its CSV and status give the motor span its own column and each point its id (what draw
# --point takes), and order the points by their parameters, so that a value added later takes
# its place among the others. Run from the repository root.
set -u
check_name=check_summary
. tests/lib.sh
cat >"$T/unstable.yaml" <<'YAML'
name: unstable
W: 16
Q: 0.25
kappa: 1e-3
rho_M: 0.061
motor_span: segment
f0: [0.02]
realizations: 5
seed: 1
measure: [linear]
YAML
D=$T/u.db
"$M" run "$T/unstable.yaml" --db "$D" --threads 2 >"$T/run.out" 2>"$T/run.err" ||
    bad "run unstable.yaml: $(cat "$T/run.err")"
[ "$(q "$D" "SELECT group_concat(r.idx) FROM results s JOIN realizations r ON r.id = s.realization_id
            WHERE s.shear_unstable = 1")" = 4 ] &&
    [ "$(q "$D" "SELECT count(*) FROM results WHERE shear_unstable = (G < 0)")" = 5 ] &&
    ok "results.shear_unstable = 1 exactly for the realization with G < 0 (idx 4)" ||
    bad "shear_unstable: $(q "$D" 'SELECT realization_id, G, shear_unstable FROM results')"
[ "$(q "$D" "SELECT n, n_unstable FROM point_summary")" = "5|1" ] &&
    ok "point_summary: n = 5, n_unstable = 1" || bad "n, n_unstable: $(q "$D" 'SELECT n, n_unstable FROM point_summary')"
# the means and standard error over the 4 stable realizations, computed directly
cmp=$(q "$D" "WITH d AS (SELECT G, G / G0 AS R, G0 FROM results WHERE G >= 0),
              m AS (SELECT avg(G) AS G, avg(R) AS R, avg(G0) AS G0, count(*) AS n FROM d),
              e AS (SELECT sqrt(sum((d.G - m.G) * (d.G - m.G)) / (m.n - 1) / m.n) AS se FROM d, m)
              SELECT abs(p.G - m.G) <= 1e-15 * abs(m.G) AND abs(p.G_G0 - m.R) <= 1e-14 * m.R
                     AND abs(p.G0 - m.G0) <= 1e-15 * m.G0 AND abs(p.G_se - e.se) <= 1e-12 * e.se
                     AND abs(p.G - (SELECT avg(G) FROM results)) > 1e-4
              FROM point_summary p, m, e")
[ "$cmp" = 1 ] && ok "the means of G, G/G0, G0 and G_se are over the G >= 0 rows only (the all-rows mean differs)" ||
    bad "point means over stable rows: '$cmp'"
grep -q '^1 realization unstable to shear (G < 0, column n_unstable) is left out of the means$' "$T/run.out" &&
    ok "run's closing table says that 1 realization is left out" || { bad "run's closing table:"; cat "$T/run.out"; }
"$M" status --db "$D" | grep -q '^  1 done realizations are unstable to shear (G < 0): left out' &&
    ok "status says how many are left out" || bad "status: $("$M" status --db "$D")"

# a rerun with another measure: twin points, announced before the run, told apart by settings
sed 's/^measure: .*/measure: [linear, nonaffine]/; s/^realizations: .*/realizations: 1/' "$T/unstable.yaml" >"$T/twin_settings.yaml"
"$M" run "$T/twin_settings.yaml" --db "$D" --threads 2 >/dev/null 2>"$T/tw.err" || bad "run twin_settings.yaml"
grep -q "^1 of the new points are new only because their settings differ from points already stored under campaign 'unstable' .*the stored point 1 (W=.*) has {\"measure\":\"linear\",.*the new one {\"measure\":\"linear+nonaffine\"," "$T/tw.err" &&
    [ "$(q "$D" "SELECT count(DISTINCT settings), count(*) FROM point_summary WHERE campaign = 'unstable'")" = "2|2" ] &&
    ok "run announces 1 new point whose settings differ; point_summary.settings tells the twins apart" ||
    { bad "twin settings:"; cat "$T/tw.err"; }
q "$D" "SELECT n FROM point_summary WHERE campaign = 'unstable' AND settings LIKE '%nonaffine%'" | grep -qx 1 || bad "twin point n"

# a near twin: a value typed another way (within 1 % of a stored one, all else equal) is
# named by validate --db before the run and by run, with both values
f0=$(q "$D" "SELECT f0 FROM points WHERE campaign_id = (SELECT id FROM campaigns WHERE name = 'unstable') LIMIT 1")
near=$(awk -v x="$f0" 'BEGIN { printf "%.4g", x * 1.004 }')
sed "s/^f0: .*/f0: $near/; s/^realizations: .*/realizations: 1/" "$T/unstable.yaml" >"$T/near.yaml"
cp "$D" "$T/near.db"
"$M" validate "$T/near.yaml" --db "$T/near.db" >"$T/nv.out" 2>&1
"$M" run "$T/near.yaml" --db "$T/near.db" --threads 2 >/dev/null 2>"$T/nr.err"
w="warning: 1 new points lie within 1 % of a point stored under campaign 'unstable' in one value: f0 = $near is 0.4 % from the stored f0 = $f0; if both mean the same point, write the stored value"
grep -qxF "$w" "$T/nv.out" && grep -qxF "$w" "$T/nr.err" &&
    ok "validate --db and run warn of the near twin: f0 = $near beside the stored $f0" ||
    { bad "near twin: want $w"; cat "$T/nv.out" "$T/nr.err"; }

# the motor-free twin: G0 and Gamma0 of the active point = G and Gamma of the passive point
cat >"$T/twin.yaml" <<'YAML'
name: twin
W: 8
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.2]
motor_span: segment
f0: 0.02
realizations: 2
seed: 3
measure: [linear, nonaffine]
YAML
"$M" run "$T/twin.yaml" --db "$T/t.db" --quiet || bad "run twin.yaml"
tw=$(q "$T/t.db" "SELECT count(*), total(a.G0 = b.G AND a.Gamma0 = b.Gamma AND a.Gamma != a.Gamma0)
                  FROM (SELECT r.idx, s.* FROM results s JOIN realizations r ON r.id = s.realization_id
                        JOIN points p ON p.id = r.point_id WHERE p.rho_m > 0) a
                  JOIN (SELECT r.idx, s.* FROM results s JOIN realizations r ON r.id = s.realization_id
                        JOIN points p ON p.id = r.point_id WHERE p.rho_m = 0) b USING (idx)")
[ "$tw" = "2|2.0" ] && ok "G0, Gamma0 of the active realizations = G, Gamma of the passive twin, exactly" ||
    bad "twin: '$tw'"
g=$(q "$T/t.db" "SELECT abs(Gamma0 - (SELECT avg(Gamma) FROM point_summary WHERE rho_m = 0)) < 1e-12 * Gamma0
                 FROM point_summary WHERE rho_m > 0")
[ "$g" = 1 ] && ok "point_summary.Gamma0 = the passive point's mean Gamma" || bad "point_summary.Gamma0: '$g'"

# summary: '-' for NULL standard errors, aligned columns whatever the value, exact CSV
cat >"$T/odd.yaml" <<'YAML'
name: odd_values
W: 8
Q: 0.25
kappa: 1e-3
rho_M: 0.2
motor_span: segment
f0: [0, 0.00234035, 0.1]
realizations: 1
seed: 1
measure: [linear]
YAML
"$M" run "$T/odd.yaml" --db "$D" --quiet || bad "run odd.yaml"
"$M" summary --db "$D" >"$T/sum.txt" || bad "summary exits non-zero"
lens=$(grep -v 'left out' "$T/sum.txt" | awk '{ print length($0) }' | sort -u | wc -l)
[ "$lens" = 1 ] && [ "$(wc -l <"$T/sum.txt")" = 7 ] && ok "summary: 5 points + header + note, every line as wide" ||
    { bad "summary not aligned:"; cat "$T/sum.txt"; }
grep -q '^odd_values .* 0\.00234035 .*  -$' "$T/sum.txt" && ! grep -q '+-' "$T/sum.txt" &&
    ok "summary: f0 = 0.00234035 printed exactly, a NULL standard error as '-'" ||
    { bad "summary cells:"; cat "$T/sum.txt"; }
"$M" summary --db "$D" odd_values --csv >"$T/sum.csv" || bad "summary --csv exits non-zero"
[ "$(sed -n 1p "$T/sum.csv")" = "campaign,point_id,W,Q,kappa,rho_M,f0,motor,motor_span,n_sub,n,n_unstable,G,G_se,G_G0,G_G0_se" ] &&
    [ "$(wc -l <"$T/sum.csv")" = 4 ] && ok "summary --csv: header and one line per point of the campaign" ||
    { bad "summary --csv:"; cat "$T/sum.csv"; }
got=$(awk -F, '$7 == "0.1" { print $13 }' "$T/sum.csv")
[ -n "$got" ] && [ "$(q "$D" "SELECT G = $got FROM point_summary WHERE campaign = 'odd_values' AND f0 = 0.1")" = 1 ] && awk -F, 'NR > 1 && $14 != "" { exit 1 }' "$T/sum.csv" &&
    ok "summary --csv: G reads back as the stored double ($got), empty G_se" || bad "csv G '$got' is not the stored G"
"$M" summary --db "$D" nosuch 2>"$T/e"; rc=$?
[ $rc = 1 ] && grep -q "no campaign named 'nosuch'" "$T/e" && ok "summary of an absent campaign: exit 1, named" ||
    bad "summary nosuch: rc $rc $(cat "$T/e")"

# the span in its own column, the point's id, the rows in parameter order: f0 = 0.01 added by
# a second job file (its points get ids 5 and 6) comes between 0 and 0.02
cat >"$T/span.yaml" <<'YAML'
name: span
W: 8
rho_M: 0.2
f0: [0, 0.02]
motor_span: [segment, strand]
realizations: 1
measure: [linear]
YAML
S=$T/s.db
"$M" run "$T/span.yaml" --db "$S" --quiet || bad "run span.yaml"
sed 's/^f0: .*/f0: 0.01/' "$T/span.yaml" >"$T/span2.yaml"
"$M" run "$T/span2.yaml" --db "$S" --quiet || bad "run span2.yaml"
want="1,0,dipole,segment 2,0,dipole,strand 5,0.01,dipole,segment 6,0.01,dipole,strand 3,0.02,dipole,segment 4,0.02,dipole,strand"
[ "$(q "$S" "SELECT group_concat(point_id || ':' || f0 || ':' || motor_span, ' ') FROM point_summary")" = \
  "1:0.0:segment 2:0.0:strand 3:0.02:segment 4:0.02:strand 5:0.01:segment 6:0.01:strand" ] ||
    bad "span store: point ids not as this test assumes"
"$M" summary --db "$S" --csv >"$T/span.csv" || bad "summary --csv span"
got=$(tail -n +2 "$T/span.csv" | cut -d, -f2,7,8,9 | tr '\n' ' ' | sed 's/ $//')
[ "$got" = "$want" ] &&
    ok "summary --csv: point_id, f0, motor, motor_span of point_summary, ordered by f0 then span: $got" ||
    { bad "summary --csv span rows '$got'"; cat "$T/span.csv"; }
"$M" summary --db "$S" >"$T/span.txt" || bad "summary span"
got=$(awk 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $1 == "span" {
             print $c["point_id"] "," $c["f0"] "," $c["motor"] "," $c["motor_span"] }' "$T/span.txt" |
      tr '\n' ' ' | sed 's/ $//')
[ "$got" = "$want" ] && ok "summary: columns point_id, motor and motor_span, in the same order" ||
    { bad "summary span text '$got':"; cat "$T/span.txt"; }
"$M" status --db "$S" >"$T/span.st" || bad "status span"
n=$(grep -Ec '^ +[0-9.]+ s  W=8 Q=0.25 kappa=0.001 rho_M=0.2 f0=[0-9.]+ motor=dipole motor_span=(segment|strand) n_sub=2 point_id=[1-6]$' "$T/span.st")
[ "$n" = 3 ] && ! grep -q '/strand' "$T/span.st" &&
    ok "status: the slowest points with motor, motor_span and point_id" || { bad "status span:"; cat "$T/span.st"; }
echo "$fails failed"
[ $fails -eq 0 ]
