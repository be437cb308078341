#!/bin/sh
# check_plot.sh - tools/plot_campaign.py on a small store made here with $MOTORNET: the values
# it plots (--data) equal a direct query of point_summary, to the last bit, with one curve per
# --by value and no bar where the standard error is NULL (n = 1); it writes a PNG and an SVG
# with a log axis only where the values are > 0 and span more than a decade; and it refuses an
# unknown campaign or column (listing the valid ones) and a curve that is not a function of x
# (another parameter varies, or twin points of a rerun with other settings), with exit status
# 2. Readable at any size (src/python/motornet/plot.py): on a grid of 40 series the axes take
# most of the image, with a colorbar and no 40-entry legend; 3 series get a legend inside the
# image and off the axes; parameters are named either way (--by rho_M = --by rho_m, the same
# bytes); two motor spans without --by motor_span are refused naming motor_span, and the
# module's series_params names it. Run from the repository root.
set -u
check_name=check_plot
. tests/lib.sh
PY=${PYTHON:-/usr/bin/python3}
R=$(pwd)
plot() { "$PY" "$R/tools/plot_campaign.py" "$@"; }
cat >"$T/scan.yaml" <<'YAML'
name: scan
W: 8
kappa: [1e-4, 1e-3, 1e-2]
rho_M: 0.1
motor_span: segment
f0: [0, 0.005, 0.02]
realizations: 3
YAML
cat >"$T/one.yaml" <<'YAML'
name: one
W: 8
rho_M: 0.1
motor_span: segment
f0: [0, 0.02]
YAML
for j in scan one; do
    "$M" run "$T/$j.yaml" --db "$T/p.db" --quiet >"$T/run_$j.log" 2>&1 || { bad "run $j"; cat "$T/run_$j.log"; }
done
# p2.db and p3.db: a copy of scan's points, then in p2 the same points again with other
# settings (nonaffine measured: twin points), in p3 a point at kappa 1e-3 and rho_M 0.2
cp "$T/scan.yaml" "$T/scan2.yaml"
printf 'measure: [linear, nonaffine]\n' >>"$T/scan2.yaml"
printf 'name: scan\nW: 8\nkappa: 1e-3\nrho_M: 0.2\nf0: 0.005\nmotor_span: segment\n' >"$T/scan3.yaml"
q "$T/p.db" ".backup '$T/p2.db'" && q "$T/p.db" ".backup '$T/p3.db'"
"$M" run "$T/scan2.yaml" --db "$T/p2.db" --quiet >"$T/run2.log" 2>&1 || { bad "run scan2"; cat "$T/run2.log"; }
"$M" run "$T/scan3.yaml" --db "$T/p3.db" --quiet >"$T/run3.log" 2>&1 || { bad "run scan3"; cat "$T/run3.log"; }
if ! "$PY" -c 'import matplotlib' 2>/dev/null; then
    bad "no matplotlib for $PY (make deps installs python3-matplotlib)"; echo "$fails failed"; exit 1
fi
# same COLUMNS A B: the CSV files A and B have equal rows, field by field ("" = NULL), numbers to
# 1e-14 relative: the tool prints the stored doubles exactly (repr), but SQLite's printf('%.17g')
# is off by an ulp or so
same() {
    [ "$(wc -l <"$2")" -eq "$(wc -l <"$3")" ] && [ "$(wc -l <"$2")" -gt 0 ] &&
        paste -d '|' "$2" "$3" | awk -F'[,|]' -v n="$1" '
            { for (i = 1; i <= n; i++) { a = $i; b = $(i + n)
                d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b
                if ((a == "") != (b == "") || d > 1e-14 * m) bad = 1 } }
            END { exit bad }'
}
nul() { echo "CASE WHEN $1 IS NULL THEN '' ELSE printf('%.17g', $1) END"; }

# 1. --data: the plotted x, y, err per curve = point_summary (sqlite3), ordered by curve then x
plot --db "$T/p.db" scan --x f0 --y G_G0 --by kappa --data >"$T/d1.csv" 2>"$T/d1.err" ||
    { bad "plot --data"; cat "$T/d1.err"; }
[ "$(head -1 "$T/d1.csv")" = "kappa,f0,G_G0,G_G0_se" ] && ok "CSV header kappa,f0,G_G0,G_G0_se" ||
    bad "CSV header '$(head -1 "$T/d1.csv")'"
tail -n +2 "$T/d1.csv" >"$T/d1.rows"
q "$T/p.db" "SELECT printf('%.17g', kappa), printf('%.17g', f0), $(nul G_G0), $(nul G_G0_se)
    FROM point_summary WHERE campaign = 'scan' ORDER BY kappa, f0" | tr '|' , >"$T/q1.rows"
same 4 "$T/d1.rows" "$T/q1.rows" && ok "scan: G/G0 vs f0 by kappa, 9 points = point_summary" ||
    { bad "plotted data differ from point_summary"; paste -d '|' "$T/d1.rows" "$T/q1.rows"; }
[ "$(cut -d, -f1 "$T/d1.rows" | sort -u | wc -l)" -eq 3 ] && ok "three curves (kappa)" || bad "curves"

# 2. n = 1: G_se is NULL, the error column empty; another campaign of the store is not mixed in
plot --db "$T/p.db" one --x f0 --y G --data 2>"$T/d2.err" | tail -n +2 >"$T/d2.rows"
q "$T/p.db" "SELECT printf('%.17g', f0), $(nul G), $(nul G_se) FROM point_summary
    WHERE campaign = 'one' ORDER BY f0" | tr '|' , >"$T/q2.rows"
same 3 "$T/d2.rows" "$T/q2.rows" && [ "$(cut -d, -f3 "$T/d2.rows" | tr -d '\n')" = "" ] &&
    ok "one (n = 1): G vs f0 = point_summary, no error bars" ||
    { bad "campaign one"; cat "$T/d2.rows" "$T/q2.rows" "$T/d2.err"; }

# 3. --where
plot --db "$T/p.db" scan --x kappa --y G --by f0 --where 'f0 > 0' --data | tail -n +2 >"$T/d3.rows"
q "$T/p.db" "SELECT printf('%.17g', f0), printf('%.17g', kappa), $(nul G), $(nul G_se)
    FROM point_summary WHERE campaign = 'scan' AND f0 > 0 ORDER BY f0, kappa" | tr '|' , >"$T/q3.rows"
same 4 "$T/d3.rows" "$T/q3.rows" && [ "$(wc -l <"$T/d3.rows")" -eq 6 ] &&
    ok "--where 'f0 > 0': G vs kappa by f0, 6 points = point_summary" || bad "--where"

# 3b. twin points: only the nonaffine set has Gamma, so Gamma vs f0 is one point per f0 again
plot --db "$T/p2.db" scan --x f0 --y Gamma --by kappa --data 2>"$T/d4.err" | tail -n +2 >"$T/d4.rows"
q "$T/p2.db" "SELECT printf('%.17g', kappa), printf('%.17g', f0), $(nul Gamma), $(nul Gamma_se)
    FROM point_summary WHERE campaign = 'scan' AND Gamma IS NOT NULL ORDER BY kappa, f0" |
    tr '|' , >"$T/q4.rows"
same 4 "$T/d4.rows" "$T/q4.rows" && [ "$(wc -l <"$T/d4.rows")" -eq 9 ] &&
    grep -q 'left out 9 of 18 points without a value of Gamma' "$T/d4.err" &&
    ok "twin points: Gamma vs f0 by kappa from the nonaffine set, 9 points = point_summary" ||
    { bad "Gamma of the twin points"; cat "$T/d4.err"; }

# 4. the pictures, and the axes: kappa 1e-4..1e-2 log; f0 (with 0) linear; G/G0 1..367 log,
# G 0.0057..0.022 (less than a decade) linear
plot --db "$T/p.db" scan --x kappa --y G --by f0 --out "$T/a.png" 2>"$T/a.err" &&
    [ "$(head -c 8 "$T/a.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
    grep -q '<svg' "$T/a.svg" && grep -q '3 curves, 9 points; legend of 3; x kappa log, y G linear' "$T/a.err" &&
    ok "a.png + a.svg: $(sed 's/.*: //' "$T/a.err")" || { bad "PNG/SVG of G vs kappa"; cat "$T/a.err"; }
plot --db "$T/p.db" one --x f0 --y G --out "$T/one.png" 2>"$T/one.err" &&
    grep -q 'one.svg: 1 curve, 2 points; x f0 linear, y G linear$' "$T/one.err" &&
    ok "one series, no --by: $(sed 's/.*: //' "$T/one.err")" || { bad "one series"; cat "$T/one.err"; }
(cd "$T" && plot --db p.db scan --x f0 --y G_G0 --by kappa) 2>"$T/b.err" &&
    [ -s "$T/scan_G_G0_vs_f0.png" ] && [ -s "$T/scan_G_G0_vs_f0.svg" ] &&
    grep -q 'x f0 linear, y G_G0 log' "$T/b.err" &&
    ok "default output scan_G_G0_vs_f0.png/.svg: $(sed 's/.*: //' "$T/b.err")" ||
    { bad "default output / axes"; cat "$T/b.err"; }

# 5. readable at any size. geometry PNG DB CAMPAIGN X Y BY: the figure the tool draws for
# these arguments (the module's, as plot_campaign.py calls it), where its parts landed, and
# whether the PNG the tool wrote has its size (so it is that figure)
cat >"$T/geometry.py" <<'PY'
import struct, sys
sys.path.insert(0, sys.argv[1])
from motornet import plot
png, db, camp, x, y, by = sys.argv[2:8]
rows, _ = plot.campaign_rows(db, camp)
fig = plot.quantity_figure(rows, x, y, by.split(","), title=camp)
g = plot.figure_geometry(fig)
with open(png, "rb") as f:
    w, h = struct.unpack(">II", f.read(24)[16:24])
same = abs(w - g["size_in"][0] * 150) < 1 and abs(h - g["size_in"][1] * 150) < 1
print("axes %.2f colorbars %d legends %s over %d inside %d png %s" % (
    g["axes_fraction"], g["colorbars"], ",".join(map(str, g["legends"])) or "none",
    g["legends_over_axes"], g["inside"], "same" if same else "%dx%d" % (w, h)))
PY
geometry() { "$PY" "$T/geometry.py" "$R/src/python" "$@"; }
cat >"$T/grid.yaml" <<'YAML'
name: grid
W: 8
kappa: {logspace: [1e-4, 1e-1, 20]}
rho_M: [0.1, 0.2]
motor_span: segment
f0: [0, 0.02]
realizations: 1
YAML
"$M" run "$T/grid.yaml" --db "$T/g.db" --quiet >"$T/run_g.log" 2>&1 || { bad "run grid"; cat "$T/run_g.log"; }
plot --db "$T/g.db" grid --x f0 --y G_G0 --by kappa,rho_M --out "$T/g40.png" 2>"$T/g40.err" ||
    { bad "plot of 40 series"; cat "$T/g40.err"; }
g=$(geometry "$T/g40.png" "$T/g.db" grid f0 G_G0 kappa,rho_M 2>&1)
echo "$g" | awk '{ exit !($2 > 0.5 && $4 == 1 && $6 == "2" && $8 == 0 && $10 == 1 && $12 == "same") }' &&
    grep -q '40 curves, [0-9]* points; colour kappa (colorbar, log); line style rho_M;' "$T/g40.err" &&
    ok "40 series (20 kappa x 2 rho_M): $g: a log colorbar for kappa, 2 line styles for rho_M" ||
    { bad "40 series: $g"; cat "$T/g40.err"; }
# (3 series: the default output of section 4)
g=$(geometry "$T/scan_G_G0_vs_f0.png" "$T/p.db" scan f0 G_G0 kappa 2>&1)
echo "$g" | awk '{ exit !($2 > 0.4 && $4 == 0 && $6 == "3" && $8 == 0 && $10 == 1 && $12 == "same") }' &&
    ok "3 series: $g: a legend of 3 inside the image, off the axes" || { bad "3 series: $g"; cat "$T/b.err"; }

# 6. parameters as the job file names them: the same plot as section 5's (--by kappa,rho_M),
# to the byte, and the same data
plot --db "$T/g.db" grid --x f0 --y G_G0 --by kappa,rho_m --out "$T/lower.png" 2>/dev/null &&
    cmp -s "$T/g40.png" "$T/lower.png" && cmp -s "$T/g40.svg" "$T/lower.svg" &&
    [ "$(plot --db "$T/g.db" grid --x sigma_M --y G --by kappa,rho_M --data 2>/dev/null | md5sum)" = \
      "$(plot --db "$T/g.db" grid --x sigma_m --y G --by kappa,rho_m --data 2>/dev/null | md5sum)" ] &&
    ok "--by rho_M and --by rho_m: the same PNG and SVG bytes; --x sigma_M = sigma_m" ||
    bad "rho_M and rho_m give different plots"

# 7. two motor spans: motor_span counts as a varying parameter, named; with it in --by, 4 curves
cat >"$T/span.yaml" <<'YAML'
name: span
W: 8
kappa: [1e-3, 1e-2]
rho_M: 0.2
f0: [0, 0.02]
motor_span: [segment, strand]
realizations: 1
YAML
"$M" run "$T/span.yaml" --db "$T/s.db" --quiet >"$T/run_s.log" 2>&1 || { bad "run span"; cat "$T/run_s.log"; }
for by in kappa kappa,motor; do
    plot --db "$T/s.db" span --x f0 --y G --by $by --out "$T/sp.png" 2>"$T/sp.err"
    s=$?
    [ $s -eq 2 ] && grep -q "kappa = 0.001.* has several points at one f0: motor_span varies too; add it to --by" "$T/sp.err" &&
        ok "two spans, --by $by: $(cat "$T/sp.err")" || bad "two spans, --by $by: status $s, $(cat "$T/sp.err")"
done
plot --db "$T/s.db" span --x f0 --y G --by kappa,motor_span --out "$T/sp.png" 2>"$T/sp.err" &&
    grep -q '4 curves, 8 points; legend of 4' "$T/sp.err" && ok "two spans, --by kappa,motor_span: 4 curves" ||
    { bad "two spans by kappa,motor_span"; cat "$T/sp.err"; }

# series_params (the report's --by): the parameters that vary, less the one sigma_M = rho_M f0
# fixes
sp=$("$PY" -c "import sys; sys.path.insert(0, '$R/src/python'); from motornet import plot
for db, c, x in (('$T/s.db', 'span', 'f0'), ('$T/g.db', 'grid', 'f0'), ('$T/g.db', 'grid', 'sigma_m')):
    print(','.join(plot.series_params(plot.campaign_rows(db, c)[0], x)), end=' ')")
[ "$sp" = "kappa,motor_span kappa,rho_M kappa,rho_M " ] &&
    ok "series_params: span by f0 -> kappa,motor_span; grid by f0 or sigma_M -> kappa,rho_M" ||
    bad "series_params: '$sp'"

# 8. refusals, exit status 2, naming what is valid
refuse() { # LABEL PATTERN ARGS...
    l=$1; p=$2; shift 2
    plot "$@" >"$T/r.out" 2>"$T/r.err"
    s=$?
    [ $s -eq 2 ] && grep -q "$p" "$T/r.err" && ok "$l: $(cat "$T/r.err")" ||
        { bad "$l: status $s, $(cat "$T/r.err")"; }
}
refuse "unknown campaign" "campaign 'scna' is not in .*it holds: one, scan" --db "$T/p.db" scna --x f0 --y G
refuse "unknown column" "no such column; it has: .*rho_M, f0, sigma_M, .*G_G0, G_G0_se, .*motor_span" --db "$T/p.db" scan --x f0 --y G_mean
refuse "text column as x" "a text column" --db "$T/p.db" scan --x motor --y G
refuse "kappa varies too" "several points at one f0: kappa varies too" --db "$T/p.db" scan --x f0 --y G
refuse "rho_M varies too" "kappa = 0.001 has several points at one f0: rho_M varies too" \
    --db "$T/p3.db" scan --x f0 --y G --by kappa
refuse "twin points" "twin points of a job rerun with other settings" --db "$T/p2.db" scan --x f0 --y G --by kappa
refuse "not measured" "no values of Gamma" --db "$T/p.db" scan --x f0 --y Gamma
refuse "not a store" "not a motornet store" --db "$T/scan.yaml" scan --x f0 --y G
refuse "no such file" "no such file" --db "$T/nothing.db" scan --x f0 --y G

echo "$fails failed"
[ $fails -eq 0 ]
