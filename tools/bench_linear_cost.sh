#!/bin/sh
# bench_linear_cost.sh - what the linear response costs beside the relaxation, per size: one
# passive realization (Q = 0.25, kappa = 1e-3, seed 1, newton) per W, run twice, side by side:
# `--measure none` (the relaxation alone) and `--measure linear --fd-dgamma 0` (the same plus G
# by linear response). CPU = user + sys of the process, peak memory = maximum resident size
# (/usr/bin/time -v). Usage: sh tools/bench_linear_cost.sh [W ...] (default 64 128); prints
# and appends to build/bench/linear_cost.tsv. Resumable: a W already in the TSV is skipped.
set -eu
M=${MOTORNET:-build/motornet}
OUT=build/bench/linear_cost.tsv
mkdir -p build/bench
[ -s "$OUT" ] || printf 'W\tnodes\trelax_cpu_s\twith_G_cpu_s\tG_cpu_s\trelax_MB\twith_G_MB\tG\n' >"$OUT"
run() { # W measure-args... -> "cpu_s max_rss_kB", the JSON in $T
    W=$1
    shift
    /usr/bin/time -v "$M" realize --W "$W" --Q 0.25 --kappa 1e-3 --seed 1 --method newton \
        "$@" --json >"$T" 2>"$T.time"
    awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} /Maximum resident/ {m = $2}
        END {printf "%.2f %d\n", u + s, m}' "$T.time"
}
T=$(mktemp)
trap 'rm -f "$T" "$T.time"' EXIT
[ $# -gt 0 ] || set -- 64 128
for W in "$@"; do
    if awk -v w="$W" 'NR > 1 && $1 == w {f = 1} END {exit !f}' "$OUT"; then
        continue
    fi
    r=$(run "$W" --measure none)
    r_cpu=${r% *} r_kb=${r#* }
    r=$(run "$W" --measure linear --fd-dgamma 0)
    g_cpu=${r% *} g_kb=${r#* }
    nodes=$(sed -n 's/.*"n_nodes": *\([0-9]*\).*/\1/p' "$T")
    G=$(sed -n 's/.*"G": *\([-0-9.e+]*\).*/\1/p' "$T")
    awk -v W="$W" -v n="$nodes" -v r="$r_cpu" -v g="$g_cpu" -v rk="$r_kb" -v gk="$g_kb" -v G="$G" \
        'BEGIN {printf "%s\t%s\t%.2f\t%.2f\t%.2f\t%.0f\t%.0f\t%s\n", W, n, r, g, g - r, rk / 1024, gk / 1024, G}' >>"$OUT"
done
column -t "$OUT"
