#!/bin/sh
# cost_calibrate.sh - the measurements behind `motornet validate`'s cost model
# (shard_cost_estimate, include/shard.h): CPU seconds (user + sys) per realization of
# `motornet run JOB --threads 1` for small jobs that vary one factor of the model each (the
# size, motors above the buckling load, strand motors, a strain ramp, the non-affinity), each
# with the default relaxer and with newton, side by side in one run so the ratios hold under
# load. The cases of one W share their networks (the seeds depend on W, Q and the index only),
# so a factor is the ratio of two cases of the same W. A realization that fails (exit 3)
# counts with the CPU it took. Usage: nice -n 19 sh tools/cost_calibrate.sh (about 6 CPU
# minutes); prints and appends to build/bench/cost.tsv, resumable: a case already in it is
# skipped.
set -eu
M=${MOTORNET:-build/motornet}
OUT=build/bench/cost.tsv
mkdir -p build/bench
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
[ -s "$OUT" ] || printf 'case\tmethod\trealizations\tcpu_s\tcpu_s_per_realization\tfailed\n' >"$OUT"
one() { # NAME REALIZATIONS YAML-LINES: one job, run with the default relaxer and with newton
    name=$1 n=$2 body=$3
    for method in default newton; do
        awk -v c="$name" -v m="$method" '$1 == c && $2 == m {f = 1} END {exit !f}' "$OUT" && continue
        {
            printf 'name: %s\nQ: 0.25\nseed: 1\nrealizations: %s\n%s\n' "$name" "$n" "$body"
            [ "$method" = default ] || printf 'relax: {method: %s}\n' "$method"
        } >"$T/job.yaml"
        rm -f "$T/c.db"
        /usr/bin/time -f '%U %S' -o "$T/time" "$M" run "$T/job.yaml" --db "$T/c.db" --threads 1 \
            --quiet >/dev/null 2>&1 || [ $? -eq 3 ]
        failed=$(sqlite3 "$T/c.db" "SELECT count(*) FROM realizations WHERE status = 'failed'")
        # the last line: time writes "Command exited with non-zero status 3" before it
        tail -n 1 "$T/time" | awk -v c="$name" -v m="$method" -v n="$n" -v f="$failed" \
            '{printf "%s\t%s\t%d\t%.2f\t%.4f\t%d\n", c, m, n, $1 + $2, ($1 + $2) / n, f}' >>"$OUT"
    done
}
one passive_W16 16 'W: 16
kappa: 1e-3
f0: 0'
one nonaffine_W16 16 'W: 16
kappa: 1e-3
f0: 0
measure: [linear, nonaffine]'
one ramp_passive_W16 16 'W: 16
kappa: 1e-3
f0: 0
measure: [linear, ramp]
ramp: {min: 0.001, max: 1, steps: 20}'
one dipole_W16 16 'W: 16
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: segment'
one ramp_dipole_W16 16 'W: 16
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: segment
measure: [linear, ramp]
ramp: {min: 0.001, max: 1, steps: 20}'
one strand_W16 16 'W: 16
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: strand'
one passive_W24 8 'W: 24
kappa: 1e-3
f0: 0'
one dipole_W24 8 'W: 24
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: segment'
one strand_W24 8 'W: 24
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: strand'
one passive_W32 8 'W: 32
kappa: 1e-3
f0: 0'
one dipole_W32 8 'W: 32
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: segment'
one strand_W32 8 'W: 32
kappa: 1e-3
rho_M: 0.061
f0: 0.02
motor_span: strand'
one passive_W48 4 'W: 48
kappa: 1e-3
f0: 0'
column -t "$OUT"
