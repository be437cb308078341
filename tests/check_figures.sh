#!/bin/sh
# check_figures.sh - the paper's figures end to end at CI size, with $MOTORNET (the binary under
# test): the jobs/fig*_ci.yaml campaigns run, and the results that already hold at W = 16 are
# asserted from the store: G ~ kappa at low kappa; dipole motors at kappa = 1e-3 leave G
# unchanged below their threshold and raise G/G0 above 2 beyond it, and the threshold moves
# with kappa; restlength motors barely change G; Gamma with motors above threshold < without.
# Then tools/plot_figures.py writes non-empty PNGs whose plotted values equal direct queries,
# and motornet draw writes its SVG and extended XYZ; the SQL of docs/REPRODUCTION*.md runs on
# the store. Run from the repository root.
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
PY=${PYTHON:-/usr/bin/python3}
T=$(mktemp -d /tmp/motornet_check_figures.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
q() { sqlite3 "$T/ci.db" "$1"; }
# within VALUE LO HI: LO <= VALUE <= HI (floats)
within() { awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v != "" && v + 0 >= lo && v + 0 <= hi) }'; }

# 1. every CI-sized figure campaign runs
for j in jobs/fig*_ci.yaml; do
    if "$M" run "$j" --db "$T/ci.db" --threads 2 --quiet; then ok "ran $j"; else bad "run $j"; fi
done
# the paper-size jobs (too long to run here) validate: grammar, ranges, networks buildable
for j in jobs/*_paper.yaml; do
    "$M" validate "$j" >"$T/validate.out" 2>&1 && ok "validate $j" ||
        { bad "validate $j"; cat "$T/validate.out"; }
done
[ "$(q "SELECT count(*) FROM realizations WHERE status != 'done'")" = 0 ] &&
    ok "every realization done" || bad "realizations not done"

# 1b. the SQL of docs/REPRODUCTION*.md (printed against docs/data/figures.db)
# runs as printed on this store, its campaign names (the _paper ones, and any without a
# suffix) mapped to the _ci companions (the _strand campaigns and finite_size have none: their
# queries run and return no rows), all blocks in one session (act and active_sigma_c are views
# of the store)
mkdir -p "$T/blocks"
awk -v out="$T/blocks" -f tests/doc_blocks.awk docs/REPRODUCTION*.md
where() { # BLOCKFILE -> FILE.md:LINE
    b=$(basename "$1"); b=${b#*_}; b=${b%%.sql*}
    echo "$(echo "${b%_*}" | sed 's/^docs_/docs\//'):${b##*_}"
}
for b in "$T"/blocks/[0-9]*.sql; do
    echo ".print -- block $(where "$b")"
    sed -e "s/'\(fig[0-9]_[a-z_]*\)_paper'/'\1'/g" -e "s/'\(fig[0-9]_[a-z_]*\)'/'\1_ci'/g" "$b"
done >"$T/repro.sql"
nb=$(grep -c '^\.print -- block' "$T/repro.sql")
if sqlite3 -bail "$T/ci.db" <"$T/repro.sql" >"$T/repro.out" 2>&1 && [ "$nb" -ge 8 ]; then
    ok "docs/REPRODUCTION*.md: their $nb SQL blocks run on the CI store ($(wc -l <"$T/repro.out") lines)"
else
    bad "docs/REPRODUCTION*.md SQL ($nb blocks) fails in $(grep '^-- block' "$T/repro.out" | tail -1):"
    tail -n 5 "$T/repro.out"
fi

# 1c. the shipped W = 64 store (docs/data/figures.db): every SQL block of REPRODUCTION*.md that
# reads a _paper campaign runs on it read-only and prints exactly the ```text block that
# follows it in the document (its numbers are the store's, not copied by hand)
SHIPPED=docs/data/figures.db
if [ -f "$SHIPPED" ]; then
    np=0
    for b in "$T"/blocks/[0-9]*.sql; do
        grep -q "_paper'" "$b" || continue
        np=$((np + 1))
        w=$(where "$b")
        k=$(basename "$b" | cut -c1-3)
        txt=$(ls "$T"/blocks/"$(printf %03d "$(expr "$k" + 1)")"_*.text 2>/dev/null)
        if [ -z "$txt" ]; then bad "$w: a _paper query without its printed output"
            continue; fi
        sqlite3 -readonly -header -column "$SHIPPED" <"$b" >"$T/shipped.out" 2>&1
        if diff -b "$txt" "$T/shipped.out" >"$T/shipped.diff"; then
            ok "$w on $SHIPPED prints what the document prints"
        else bad "$w on $SHIPPED differs from the document:"; head -20 "$T/shipped.diff"; fi
    done
    [ $np -ge 1 ] && ok "$np queries of the W = 64 store checked" || bad "no _paper query in docs/REPRODUCTION*.md"
fi

# 2. passive G ~ kappa at low kappa: least-squares slope of ln G vs ln kappa, kappa <= 1e-3
slope=$(q "WITH d AS (SELECT ln(kappa) AS x, ln(G) AS y FROM point_summary
           WHERE campaign = 'fig2_passive_kappa_ci' AND kappa <= 1.0001e-3 AND G > 0)
           SELECT (count(*) * sum(x * y) - sum(x) * sum(y)) / (count(*) * sum(x * x) - sum(x) * sum(x))
           FROM d")
within "$slope" 0.8 1.2 && ok "slope of log G vs log kappa at kappa <= 1e-3: $slope (0.8..1.2)" ||
    bad "slope of log G vs log kappa: '$slope' (want 0.8..1.2)"

# 3. dipole motors, Q = 1/4, rho_M = 0.061, mean G/G0 over 2 realizations (common networks)
r() { q "SELECT G_G0 FROM point_summary WHERE campaign = 'fig5_motor_kappa_ci' AND motor = '$1'
         AND abs(kappa - $2) < 1e-12 AND abs(f0 - $3) < 1e-12"; }
below=$(r dipole 1e-3 0.003)
within "$below" 0.95 1.05 && ok "kappa 1e-3, f0 0.003 (below 8 kappa): G/G0 = $below (1 +- 0.05)" ||
    bad "below threshold G/G0 = '$below' (want 1 +- 0.05)"
above=$(r dipole 1e-3 0.02)
within "$above" 2 1e9 && ok "kappa 1e-3, f0 0.02 (above 8 kappa): G/G0 = $above (> 2)" ||
    bad "above threshold G/G0 = '$above' (want > 2)"
soft=$(r dipole 1e-4 0.003)
within "$soft" 2 1e9 && ok "threshold moves with kappa: kappa 1e-4, f0 0.003: G/G0 = $soft (> 2, vs $below at kappa 1e-3)" ||
    bad "kappa 1e-4, f0 0.003: G/G0 = '$soft' (want > 2)"
rl=$(q "SELECT max(abs(G_G0 - 1)) FROM point_summary WHERE campaign = 'fig5_motor_kappa_ci'
        AND motor = 'restlength'")
within "$rl" 0 0.05 && ok "restlength motors: max |G/G0 - 1| = $rl (< 0.05)" ||
    bad "restlength max |G/G0 - 1| = '$rl' (want < 0.05)"

# 4. non-affinity: motors above threshold make the response more affine
gp=$(q "SELECT Gamma FROM point_summary WHERE campaign = 'fig7_nonaffine_ci' AND rho_m = 0")
ga=$(q "SELECT Gamma FROM point_summary WHERE campaign = 'fig7_nonaffine_ci' AND rho_m > 0")
awk -v a="$ga" -v p="$gp" 'BEGIN { exit !(a != "" && p != "" && a + 0 < p + 0) }' &&
    ok "Gamma with motors $ga < passive $gp" || bad "Gamma with motors '$ga', passive '$gp'"

# 5. motornet draw: SVG (Fig. 1 and Fig. 7 style) and extended XYZ
"$M" draw --W 8 --rho-m 0.1 --f0 0.02 --out "$T/net.svg" --no-png >"$T/draw1.json" 2>"$T/draw1.err" &&
    grep -q '<svg' "$T/net.svg" && grep -q 'fill="#d01010"' "$T/net.svg" &&
    grep -q 'clipPath' "$T/net.svg" && grep -q '"n_motors": [1-9]' "$T/draw1.json" &&
    ok "draw: SVG with filaments, motors and the box" || { bad "draw SVG"; cat "$T/draw1.err"; }
for k in passive active; do
    if [ $k = passive ]; then extra=""; else extra="--rho-m 0.061 --f0 0.02"; fi
    # shellcheck disable=SC2086
    "$M" draw --W 16 $extra --field --out "$T/$k.svg" --xyz "$T/$k.xyz" --no-png \
        >"$T/$k.json" 2>"$T/$k.err" || bad "draw --field $k: $(cat "$T/$k.err")"
done
n=$(sed -n 's/.*"n_nodes": \([0-9]*\).*/\1/p' "$T/passive.json")
[ -n "$n" ] && [ "$(head -1 "$T/passive.xyz")" = "$n" ] && [ "$(wc -l <"$T/passive.xyz")" -eq $((n + 2)) ] &&
    sed -n 2p "$T/passive.xyz" | grep -q 'Lattice="16 0 0 0 13.85640646055101[0-9] 0 0 0 1".*Properties=species:S:1:pos:R:3:crosslink:I:1:filament:I:1:motor:I:1:nonaffine:R:3' &&
    ok "draw --xyz: $n nodes, Lattice and Properties" || bad "draw --xyz header/count"
# Gamma of the drawn field (mean |dr_NA|^2 over crosslinks, from the XYZ) equals draw's Gamma
gx=$(awk 'NR > 2 && $5 == 1 { s += $8 * $8 + $9 * $9; c++ } END { printf "%.10g", s / c }' "$T/passive.xyz")
gj=$(sed -n 's/.*"Gamma": \([0-9.e+-]*\).*/\1/p' "$T/passive.json")
awk -v a="$gx" -v b="$gj" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 1e-6 * b) }' &&
    ok "the field in the XYZ gives draw's Gamma ($gx)" || bad "XYZ field Gamma $gx vs $gj"
# a store realization drawn with --db (as tools/figures.sh draws Fig. 7) is the stored state:
# its Gamma is the one in results, to the rounding of the JSON
rid=$(q "SELECT r.id FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fig7_nonaffine_ci' AND r.idx = 0 AND p.rho_m > 0 LIMIT 1")
gs=$(q "SELECT printf('%.17g', Gamma) FROM results WHERE realization_id = $rid")
gd=$("$M" draw --db "$T/ci.db" --realization "$rid" --field --out "$T/db.svg" --no-png 2>/dev/null |
    sed -n 's/.*"Gamma": *\([-0-9.e+]*\).*/\1/p')
awk -v a="$gd" -v b="$gs" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && b > 0 && d <= 1e-12 * b) }' &&
    ok "draw --db --realization $rid: Gamma $gd = the stored $gs" || bad "draw --db Gamma '$gd' vs stored '$gs'"
"$M" draw --out "$T/x.png" >/dev/null 2>"$T/bad.err"
[ $? -eq 2 ] && grep -q 'must name a .svg file' "$T/bad.err" && ok "draw refuses a non-.svg --out" ||
    bad "draw --out x.png"

# 6. the plotting tool: PNG + SVG per figure from the test database, plotted values = queries
if ! "$PY" -c 'import matplotlib' 2>/dev/null; then
    bad "no matplotlib for $PY (make deps installs python3-matplotlib)"
else
    "$PY" tools/plot_figures.py --db "$T/ci.db" --out "$T/figs" --ci --dump \
        --field "$T/passive.xyz" "$T/active.xyz" >"$T/plot.out" 2>"$T/plot.err" ||
        { bad "plot_figures.py failed"; cat "$T/plot.err"; }
    for f in 2 3 4 5 6 7; do
        p=$T/figs/fig$f.png
        if [ -s "$p" ] && [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
            [ -s "$T/figs/fig$f.svg" ]; then ok "fig$f.png ($(wc -c <"$p") bytes) and fig$f.svg"
        else bad "fig$f.png / .svg missing or empty"; fi
    done
    # a plotted value against the store: Fig. 2's inset G at kappa = 1e-3, Fig. 5's G/G0 ...
    cmpv() { # label plotted queried
        awk -v a="$2" -v b="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && b != "" && d <= 1e-12 * (b < 0 ? -b : b)) }' &&
            ok "$1: plotted $2 = queried $3" || bad "$1: plotted '$2', queried '$3'"
    }
    pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); print(repr([i["G"] for i in d["inset"] if abs(i["x"]-1e-3)<1e-12][0]))' "$T/figs/fig2.json")
    cmpv "fig2 inset G(kappa = 1e-3)" "$pv" "$(q "SELECT printf('%.17g', G) FROM point_summary WHERE campaign = 'fig2_passive_kappa_ci' AND abs(kappa - 1e-3) < 1e-12")"
    pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); s=[s for s in d["series"] if s["motor"]=="dipole" and abs(s["kappa"]-1e-3)<1e-12][0]; print(repr(s["y"][-1]))' "$T/figs/fig5.json")
    cmpv "fig5 dipole G at kappa 1e-3, largest sigma_M" "$pv" "$(q "SELECT printf('%.17g', G) FROM point_summary WHERE campaign = 'fig5_motor_kappa_ci' AND motor = 'dipole' AND abs(kappa - 1e-3) < 1e-12 ORDER BY sigma_m DESC LIMIT 1")"
    pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); print(repr([b["Gamma"] for b in d["bars"] if b["rho_m"]==0][0]))' "$T/figs/fig7.json")
    cmpv "fig7 passive Gamma" "$pv" "$(q "SELECT printf('%.17g', Gamma) FROM point_summary WHERE campaign = 'fig7_nonaffine_ci' AND rho_m = 0")"
    pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); s=d["series"][0]; print(repr(s["K"][0]))' "$T/figs/fig2.json")
    cmpv "fig2 K at the first ramp step of the smallest kappa" "$pv" "$(q "SELECT printf('%.17g', avg(c.K)) FROM curves c JOIN realizations r ON r.id = c.realization_id JOIN point_summary p ON p.point_id = r.point_id WHERE p.campaign = 'fig2_passive_kappa_ci' AND c.step = 0 AND p.kappa = (SELECT min(kappa) FROM point_summary WHERE campaign = 'fig2_passive_kappa_ci')")"
    # the finite-size figure of the shipped W = 64 store: its W = 64 point of the segment
    # rho_M = 0.12, f0 = 0.01 series and its G0 at W = 64, against direct queries
    if [ -f "$SHIPPED" ]; then
        "$PY" tools/plot_figures.py --db "$SHIPPED" --out "$T/figs_w64" --scale paper --only W \
            --dump >"$T/plotw.out" 2>&1 || { bad "plot_figures.py --only W failed"; cat "$T/plotw.out"; }
        sq() { sqlite3 -readonly "$SHIPPED" "$1"; }
        pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); s=[s for s in d["series"] if s["span"]=="segment" and s["rho_m"]==0.12 and abs(s["f0"]-0.01)<1e-9][0]; print(repr(s["G_G0"][s["W"].index(64)]))' "$T/figs_w64/finite_size.json")
        cmpv "finite size: segment rho_M 0.12 f0 0.01 G/G0 at W = 64" "$pv" "$(sq "SELECT printf('%.17g', G_G0) FROM point_summary WHERE campaign = 'fig4_motor_density_paper' AND rho_m = 0.12 AND abs(f0 - 0.01) < 1e-9")"
        pv=$("$PY" -c 'import json,sys; d=json.load(open(sys.argv[1]))["G0"]; print(repr(d["G0"][d["W"].index(64)]))' "$T/figs_w64/finite_size.json")
        cmpv "finite size: passive G0 at W = 64" "$pv" "$(sq "SELECT printf('%.17g', avg(s.G0)) FROM results s JOIN realizations r ON r.id = s.realization_id JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fig4_motor_density_paper' AND r.status = 'done' AND p.rho_m = 0.061 AND abs(p.f0 - 0.01) < 1e-9")"
    fi
fi

echo "$fails failed"
[ $fails -eq 0 ]
