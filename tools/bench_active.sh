#!/bin/sh
# bench_active.sh - the active-realization benchmark: `motornet realize` of active networks (the
# prestressed state at gamma = 0 and G by linear response, as a campaign runs them) against
# the passive realization of the same network, one process per row, side by side in one run.
# Rows go to $OUT/active.tsv: case W f0 method seed status iterations cpu_s wall_s G G0 folded
# bin stop_rule stop_ftol (what ended the main relaxation, at which tolerance). cpu_s is user +
# sys of the process (/usr/bin/time); an active realization includes the relaxation of its
# passive twin for G0. Cases: passive; dipole (segment span) at each f0 of
# BENCH_F0; strand (dipole, --motor-span strand, f0 = 0.01); restlength (f0 = 0.01, segment span:
# on the strand span the contraction spreads over the strand and relaxes in ~30 iterations).
# Environment:
#   BENCH_ACTIVE_W="32 64"   lattice sides of the full case list
#   BENCH_ACTIVE_BIG="96"    sides where only passive, dipole and strand at f0 = 0.01 run
#   BENCH_CASES="passive dipole strand restlength"   the cases of the full list
#   BENCH_F0="0.005 0.01 0.02"                       the f0 of the dipole case
#   BENCH_METHODS="newton trust"
#   BENCH_BINS=build/motornet  binaries to compare: each row runs once per binary, one after
#                            the other (side by side under the same load); the last column
#   BENCH_OPTS=""            option sets to compare, separated by ';' (e.g. "--g-rtol 0;--g-rtol
#                            1e-4"): each row runs once per binary and set, one after the other;
#                            the last column names both
#   BENCH_SECONDS=600        --max-seconds of one realization
#   BENCH_SEEDS=8            seeds of the physics check (W = 32, f0 = 0.01 and 0.02, both
#                            spans); 0: skip
#   BENCH_SPANS="segment strand"   the spans of the physics check
set -e
cd "$(dirname "$0")/.."
OUT=${OUT:-build/bench}
BINS=${BENCH_BINS:-${MOTORNET:-build/motornet}}
WS=${BENCH_ACTIVE_W-32 64}
BIG=${BENCH_ACTIVE_BIG-96}
CASES=${BENCH_CASES:-passive dipole strand restlength}
F0S=${BENCH_F0:-0.005 0.01 0.02}
METHODS=${BENCH_METHODS:-newton trust}
BUDGET=${BENCH_SECONDS:-600}
SEEDS=${BENCH_SEEDS:-8}
SPANS=${BENCH_SPANS:-segment strand}
mkdir -p $OUT
COMMON="--Q 0.25 --kappa 1e-3 --measure linear --fd-dgamma 0 --max-seconds $BUDGET --json"

# row CASE W F0 METHOD SEED EXTRA...: one realization per binary, one TSV line each on stdout.
row() {
    c=$1 w=$2 f=$3 m=$4 s=$5
    shift 5
    for bin in $BINS; do
      echo "${BENCH_OPTS:-}" | tr ';' '\n' | while read -r opts; do
        # shellcheck disable=SC2086
        /usr/bin/time -f "%U %S %e" -o $OUT/active.time $bin realize --W $w --seed $s \
            $COMMON --method $m "$@" $opts > $OUT/active.json 2> /dev/null || true
        tr ',' '\n' < $OUT/active.json | awk -v c="$c" -v w="$w" -v f="$f" -v m="$m" \
            -v s="$s" -v b="$bin${opts:+ $opts}" -v t="$(cat $OUT/active.time | tail -1)" '
            { gsub(/[{}" ]/, ""); split($0, kv, ":"); v[kv[1]] = kv[2] }
            END { split(t, tt, " ");
                  printf "%s\t%d\t%s\t%s\t%s\t%s\t%s\t%.2f\t%.2f\t%s\t%s\t%s\t%s\t%s\t%s\n", c, w,
                         f, m, s, v["stop_reason"], v["iterations"], tt[1] + tt[2], tt[3],
                         v["G"], v["G0"], v["folded_fraction"], b, v["stop_rule"],
                         v["stop_ftol"] }'
      done
    done
}

has() { case " $CASES " in *" $1 "*) return 0 ;; esac; return 1; }

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc --all) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "case\tW\tf0\tmethod\tseed\tstatus\titerations\tcpu_s\twall_s\tG\tG0\tfolded\tbin\tstop_rule\tstop_ftol\n" | tee $OUT/active.tsv
for w in $WS; do
    for m in $METHODS; do
        if has passive; then row passive $w 0 $m 1 | tee -a $OUT/active.tsv; fi
        if has dipole; then
            for f in $F0S; do
                row dipole $w $f $m 1 --rho-m 0.061 --f0 $f --motor-span segment | tee -a $OUT/active.tsv
            done
        fi
        if has strand; then
            row strand $w 0.01 $m 1 --rho-m 0.061 --f0 0.01 --motor-span strand |
                tee -a $OUT/active.tsv
        fi
        if has restlength; then
            row restlength $w 0.01 $m 1 --rho-m 0.061 --f0 0.01 --motor restlength \
                --motor-span segment |
                tee -a $OUT/active.tsv
        fi
    done
done
for w in $BIG; do
    for m in $METHODS; do
        row passive $w 0 $m 1 | tee -a $OUT/active.tsv
        row dipole $w 0.01 $m 1 --rho-m 0.061 --f0 0.01 --motor-span segment | tee -a $OUT/active.tsv
        row strand $w 0.01 $m 1 --rho-m 0.061 --f0 0.01 --motor-span strand |
            tee -a $OUT/active.tsv
    done
done
# The physics check: the same ensemble from each method (another minimum per realization is
# allowed, a shifted mean is not).
if [ "$SEEDS" -gt 0 ]; then
    : > $OUT/physics.tsv
    for sp in $SPANS; do
        for f in 0.01 0.02; do
            for m in $METHODS; do
                for s in $(seq 1 $SEEDS); do
                    row physics-$sp 32 $f $m $s --rho-m 0.061 --f0 $f --motor-span $sp \
                        >> $OUT/physics.tsv
                done
            done
        done
    done
    echo "== physics check: W = 32, $SEEDS seeds: mean G/G0 and folded fraction (s.e.) =="
    awk -F'\t' '{k = $1 " " $3 " " $4 " " $13; r = $10 / $11; n[k]++; g[k] += r; g2[k] += r * r;
                 q[k] += $12; q2[k] += $12 * $12; cpu[k] += $8; if ($6 != "converged") bad[k]++}
        END {for (k in n) {mg = g[k] / n[k]; mq = q[k] / n[k];
             sg = sqrt((g2[k] / n[k] - mg * mg) / (n[k] - 1)); sq = sqrt((q2[k] / n[k] - mq * mq) / (n[k] - 1));
             printf "span f0 method bin %s: n %d, G/G0 %.4f (%.4f), folded %.4f (%.4f), not converged %d, cpu %.1f s\n",
                    k, n[k], mg, sg, mq, sq, bad[k], cpu[k]}}' $OUT/physics.tsv | sort
fi
