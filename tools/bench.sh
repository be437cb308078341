#!/bin/sh
# make bench: the benchmarks of docs/PERFORMANCE.md, side by side in one run, results in
# build/bench/ (energy.txt, relax.tsv, lammps_*.log, linear.tsv, linear_cost.tsv,
# continuation.tsv) and tables on stdout.
# Benchmarks compare (ratios), they are not timed tests. Times are CPU seconds of one core
# (the machine is shared; wall seconds are printed too). Environment knobs:
#   BENCH_W=64        lattice side of the relaxation benchmark
#   BENCH_SECONDS=120 wall-time budget of one relaxation (a method that needs more stops with
#                     status timeout; the row says so)
#   BENCH_LAMMPS="passive restlength dipole prestressed"  the LAMMPS cases
#   BENCH_SKIP="..."  space-separated parts to skip: energy relax lammps linear active
#                     continuation (active = tools/bench_active.sh: realize of active networks
#                     against the passive one, newton and trust, its knobs in that file;
#                     continuation = tools/bench_continuation.c on a network's f0 series)
#   BENCH_CONT="32 segment 8"  W, span and the last seed of the continuation part
set -e
cd "$(dirname "$0")/.."
W=${BENCH_W:-64}
BUDGET=${BENCH_SECONDS:-120}
FTOL=1e-10
OUT=build/bench
mkdir -p $OUT
export OMP_NUM_THREADS=1
# the tools as the Makefile builds them (build/tools/), where the docs' commands run them
for b in bench_energy bench_relax bench_linear bench_continuation trace_relax; do
    make --no-print-directory -s build/tools/$b
    cp build/tools/$b $OUT/$b
done
skip() { case " $BENCH_SKIP " in *" $1 "*) return 0 ;; esac; return 1; }

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc --all) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo

if ! skip energy; then
    echo "== energy + gradient =="
    $OUT/bench_energy 64 9 | tee $OUT/energy.txt
    echo
fi

# LAMMPS minimize on the exported initial state: $1 case, $2 min_style. Writes
# $OUT/lammps_CASE_STYLE.{in,log} and appends a row to $OUT/lammps.tsv.
lammps_min() {
    d=$OUT/lammps_$1
    base=$d/state.data
    in=$OUT/lammps_$1_$2.in
    # The exported input up to its `run 0`, then the minimization. thermo_style resets
    # thermo_modify, so norm no (total, not per-atom, energy) is set again after it.
    # min_modify norm max: LAMMPS's force tolerance is then the max per-atom |f|, our stop rule.
    sed '/^run /,$d' $base.in > $in
    cat >> $in <<EOF
variable        fm atom sqrt(fx*fx+fy*fy)
compute         fmax all reduce max v_fm
thermo_style    custom step pe pxy fnorm c_fmax
thermo_modify   norm no format float %.17g
thermo          1000000
EOF
    if [ "$2" = fire ]; then
        # FIRE's step in LJ time: the stiffest mode (bond k = mu/s = 2, unit masses) has
        # omega ~ 4, so dt = 0.1 (dtmax = 1) is stable; LAMMPS's lj default 0.005 crawls.
        echo "timestep        0.1" >> $in
    fi
    cat >> $in <<EOF
timer           timeout $BUDGET
min_style       $2
min_modify      norm max
minimize        0 $FTOL 200000 2000000
print           "MOTORNET_LAMMPS_MIN pe \$(pe:%.17g) fmax \$(c_fmax:%.6e)"
EOF
    log=$OUT/lammps_$1_$2.log
    t0=$(date +%s.%N)
    ( cd $d && /usr/bin/time -f "%U %S" -o ../lammps_$1_$2.time timeout $((BUDGET * 3)) \
        lmp -var data state.data -var table state.data.table -in ../lammps_$1_$2.in \
        -log none > ../lammps_$1_$2.log 2>&1; true )
    t1=$(date +%s.%N)
    cpu=$(awk 'END {print $1 + $2}' $OUT/lammps_$1_$2.time)
    awk -v c="$1" -v s="$2" -v w0="$t0" -v w1="$t1" -v cpu="$cpu" '
        /Stopping criterion/ {sub(/.*= /, ""); stop = $0}
        /Iterations, force evaluations/ {it = $(NF-1); ev = $NF}
        /MOTORNET_LAMMPS_MIN/ {pe = $3; fm = $5}
        END {gsub(/ /, "_", stop); printf "%s\tlammps-%s\t%s\t%s\t%s\t-\t%.3f\t%.3f\t-\t-\t%s\t%s\n",
             c, s, stop, it, ev, w1 - w0, cpu, pe, fm}' $log >> $OUT/lammps.tsv
}

if ! skip relax; then
    echo "== relaxation: W = $W, Q = 0.25, kappa = 1e-3, gamma = 0.01, from the perturbed affine state, max force <= $FTOL, budget ${BUDGET} s wall per run =="
    : > $OUT/relax.tsv
    for c in passive restlength dipole; do
        $OUT/bench_relax $c $W $FTOL $BUDGET newton cg fire gsl-cg gsl-bfgs2 | tee -a $OUT/relax.tsv
    done
    echo
fi

if ! skip lammps; then
    : > $OUT/lammps.tsv
    for c in ${BENCH_LAMMPS:-passive restlength dipole prestressed}; do
        mkdir -p $OUT/lammps_$c
        if [ $c = prestressed ]; then
            # the prestressed dipole state of realize (gamma = 0, perturbed,
            # unrelaxed), the start of bench_active.sh's dipole f0 = 0.01 row; its ftol
            build/motornet realize --W $W --Q 0.25 --kappa 1e-3 --seed 1 --rho-m 0.061 --f0 0.01 \
                --motor-span segment --no-relax --export-lammps $OUT/lammps_$c/state.data --json > /dev/null
            FTOL=1e-9
        else
            $OUT/bench_relax $c $W export $OUT/lammps_$c/state.data
            FTOL=1e-10
        fi
        for s in cg fire; do
            lammps_min $c $s
        done
    done
    echo "== LAMMPS minimize (columns as relax.tsv; cpu_s = user + sys of lmp) =="
    cat $OUT/lammps.tsv
    echo
fi

if ! skip active; then
    echo "== active vs passive realize =="
    sh tools/bench_active.sh
    echo
fi

if ! skip continuation; then
    # each f0 of a network's series from the relaxed state of the one before, against directly
    # (docs/PERFORMANCE.md, "Continuation along f0"); BENCH_CONT="W SPAN SEED_LAST"
    set -- ${BENCH_CONT:-32 segment 8}
    echo "== continuation along f0 vs directly (W = $1, $2, seeds 1-$3) =="
    $OUT/bench_continuation $1 $2 1e-3 1e-1 7 1 $3 | tee $OUT/continuation.tsv
    echo
fi

if ! skip linear; then
    echo "== G by linear response vs G_fd (two Newton relaxations at +-dgamma) =="
    $OUT/bench_linear 64 | tee $OUT/linear.tsv
    echo
    echo "== the linear response's cost beside the relaxation (docs/PERFORMANCE.md) =="
    sh tools/bench_linear_cost.sh 64 128
    echo
fi

if [ -s $OUT/relax.tsv ]; then
    echo "== summary (times are CPU s of one core) =="
    cat $OUT/relax.tsv $OUT/lammps.tsv 2>/dev/null | awk -F'\t' '
        BEGIN {printf "%-11s %-13s %-10s %8s %9s %9s %9s %22s %10s\n", "case", "method",
               "status", "iter", "evals", "wall_s", "cpu_s", "energy", "max_force"}
        {printf "%-11s %-13s %-10s %8s %9s %9s %9s %22s %10s\n", $1, $2, $3, $4, $5, $7, $8, $11, $12
         cpu[$1 "/" $2] = $8}
        END {for (c in cpu) if (c ~ /lammps-cg$/) { split(c, a, "/");
                 if ((a[1] "/newton") in cpu && cpu[a[1] "/newton"] > 0)
                     printf "ratio lammps-cg / newton (%s): %.1f x\n", a[1], cpu[c] / cpu[a[1] "/newton"] }}'
fi
