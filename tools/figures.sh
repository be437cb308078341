#!/bin/sh
# figures.sh - `make figures`: the paper's figure campaigns (jobs/fig*.yaml) into one store,
# the Fig. 7 pictures with `motornet draw --field` on realization 0's network, then the plots
# (tools/plot_figures.py) into PNG + SVG. Resumable: rerun after an interruption and only the
# missing realizations run. docs/REPRODUCTION.md reads its numbers from the same store.
#   sh tools/figures.sh            full size (W = 32; about 0.9 CPU hours here)
#   SCALE=ci sh tools/figures.sh   the *_ci companions (W = 16, seconds)
#   SCALE=paper sh tools/figures.sh   the *_paper jobs (W = 64, 8 realizations, dipole motors
#                                  on both spans, finite_size_paper: W = 32 and 96, and
#                                  finite_size_128: W = 128) into
#                                  docs/data/figures.db (tens of CPU hours: run it in parts)
# Environment: MOTORNET (build/motornet), DB (out/figures.db, out/figures_ci.db or
# docs/data/figures.db), OUT (out/figures, out/figures_ci or docs/figures/w64), THREADS (all
# cores), PYTHON (/usr/bin/python3), PLOT_ONLY=1
# (draw and plot from the existing store; a binary whose relaxer defaults changed would
# otherwise add new points, with those settings, to every campaign).
set -eu
M=${MOTORNET:-build/motornet}
PY=${PYTHON:-/usr/bin/python3}
SCALE=${SCALE:-full}
case $SCALE in
full) suffix= ; db=out/figures.db ; out=out/figures ;;
ci) suffix=_ci ; db=out/figures_ci.db ; out=out/figures_ci ;;
paper) suffix=_paper ; db=docs/data/figures.db ; out=docs/figures/w64 ;;
*) echo "figures.sh: SCALE must be full, ci or paper (got '$SCALE')" >&2; exit 2 ;;
esac
DB=${DB:-$db}
OUT=${OUT:-$out}
threads=${THREADS:+--threads $THREADS}
mkdir -p "$(dirname "$DB")" "$OUT"

# The passive ramps first (Figs. 5 and 6 take their passive sigma_c from them), the n_sub and
# perturbation checks last.
jobs="fig7_nonaffine fig2_passive_kappa fig3_passive_length fig4_motor_density
      fig5_motor_kappa fig6_motor_length"
[ "$SCALE" = full ] && jobs="$jobs fig4_perturb_check fig4_nsub"
# At the paper's size the claims in question first (Figs. 7 and 4, both spans, and the finite
# size of their headline points), the long passive ramps last.
[ "$SCALE" = paper ] && jobs="fig7_nonaffine fig7_nonaffine_strand fig4_motor_density
      fig4_motor_density_strand finite_size fig5_motor_kappa fig5_motor_kappa_strand
      fig6_motor_length fig6_motor_length_strand fig2_passive_kappa fig3_passive_length"
[ "${PLOT_ONLY:-0}" = 1 ] && jobs=
files=
for j in $jobs; do files="$files jobs/$j$suffix.yaml"; done
# W = 128 (finite size, strand): half a CPU hour to an hour a realization, so the last
[ "$SCALE" = paper ] && [ -n "$jobs" ] && files="$files jobs/finite_size_128.yaml"
for f in $files; do
    echo "figures.sh: $f"
    # shellcheck disable=SC2086
    "$M" run "$f" --db "$DB" $threads --quiet
done

# Fig. 7: the field of realization 0's network, passive and with dipole motors above threshold,
# drawn from the store (`draw --db`: the realization's own parameters, seed and relaxer
# settings, so the picture's Gamma is the stored one)
fig7_id() { # the realization idx 0 of fig7's passive point (rho_m = 0) or of its largest f0
    sqlite3 "$DB" "SELECT r.id FROM realizations r JOIN points p ON p.id = r.point_id
        JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'fig7_nonaffine$suffix'
        AND r.idx = 0 AND p.motor = 'dipole' AND $1 ORDER BY p.f0 DESC, p.id DESC LIMIT 1"
}
passive=$(fig7_id "p.rho_m = 0")
active=$(fig7_id "p.rho_m > 0")
"$M" draw --db "$DB" --realization "$passive" --field --out "$OUT/fig7a_passive.svg" \
    --xyz "$OUT/fig7a_passive.xyz" >"$OUT/fig7a_passive.json"
"$M" draw --db "$DB" --realization "$active" --field --out "$OUT/fig7b_motors.svg" \
    --xyz "$OUT/fig7b_motors.xyz" >"$OUT/fig7b_motors.json"
# Fig. 1: the network with its motors
"$M" draw --db "$DB" --realization "$active" --out "$OUT/fig1_network.svg" \
    >"$OUT/fig1_network.json"

# shellcheck disable=SC2086
"$PY" tools/plot_figures.py --db "$DB" --out "$OUT" --scale "$SCALE" --dump \
    --field "$OUT/fig7a_passive.xyz" "$OUT/fig7b_motors.xyz"
# the strand span (the default; the campaigns above without a suffix name segment), where its
# campaigns exist (W = 32 and the paper's size)
[ "$SCALE" != ci ] && "$PY" tools/plot_figures.py --db "$DB" --out "$OUT/strand" --scale "$SCALE" \
    --span strand --dump --only 4,5,6,7
# the finite size of the headline points (W = 32, 64, 96, 128), at the paper's size only
[ "$SCALE" = paper ] && "$PY" tools/plot_figures.py --db "$DB" --out "$OUT" --scale paper --dump --only W
echo "figures.sh: figures in $OUT, data in $DB"
