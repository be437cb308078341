#!/bin/sh
# bench_adaptive.sh [W] [MAX] - adaptive sampling against a fixed count on the grid of
# jobs/fig4_motor_density_ci.yaml (8 points; W = 16 unless given): the adaptive rule
# {min: 4, max: MAX, target: 0.1, of: G_G0} (MAX = 32 unless given) against MAX realizations
# of every point, one after the other on one thread, into two stores in a scratch directory.
# Prints per run the realizations, the CPU seconds of the process (user + sys, /usr/bin/time)
# and the sum of the realizations' wall times, and the worst and median relative standard
# error of the mean of G/G0 over the stable (G >= 0) realizations of each point; then the
# points one by one. MOTORNET chooses the binary (default build/motornet). Run from the
# repository root; docs/ADAPTIVE.md has the numbers.
set -eu
M=${MOTORNET:-build/motornet}
W=${1:-16}
MAX=${2:-32}
D=$(mktemp -d /tmp/motornet_bench_adaptive.XXXXXX)
trap 'rm -rf "$D"' EXIT
job() { # NAME REALIZATIONS
    sed -e "s/^name: .*/name: $1/" -e "s/^W: .*/W: $W/" -e "s/^realizations: .*/realizations: $2/" \
        jobs/fig4_motor_density_ci.yaml >"$D/$1.yaml"
}
job fixed "$MAX"
job adaptive "{min: 4, max: $MAX, target: 0.1, of: G_G0}"
# Per point: f0 rho_M motor n rse (relative s.e. of the mean of G/G0, stable realizations).
points() {
    sqlite3 -separator ' ' "$1" "WITH v AS (SELECT r.point_id, s.G / s.G0 AS x FROM realizations r
        JOIN results s ON s.realization_id = r.id WHERE r.status = 'done' AND s.G >= 0),
      m AS (SELECT point_id, count(*) AS u, avg(x) AS mean FROM v GROUP BY point_id)
      SELECT p.f0, p.rho_m, p.motor, (SELECT count(*) FROM realizations WHERE point_id = p.id),
        printf('%.4f', sqrt(sum((v.x - m.mean) * (v.x - m.mean)) / (m.u - 1) / m.u) / abs(m.mean))
      FROM points p JOIN m ON m.point_id = p.id JOIN v ON v.point_id = p.id
      GROUP BY p.id ORDER BY p.id"
}
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc --all) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "grid: jobs/fig4_motor_density_ci.yaml at W = $W; adaptive {min: 4, max: $MAX, target: 0.1, of: G_G0} vs $MAX fixed"
printf '%-9s %13s %8s %10s %9s %9s\n' run realizations "CPU s" "sum wall" "worst se" "median se"
for k in fixed adaptive; do
    /usr/bin/time -f '%U %S' -o "$D/$k.time" "$M" run "$D/$k.yaml" --db "$D/$k.db" --threads 1 --quiet
    cpu=$(awk '{ printf "%.1f", $1 + $2 }' "$D/$k.time")
    n=$(sqlite3 "$D/$k.db" "SELECT count(*) FROM realizations WHERE status = 'done'")
    wall=$(sqlite3 "$D/$k.db" "SELECT printf('%.1f', sum(wall_s)) FROM realizations")
    points "$D/$k.db" >"$D/$k.pts"
    se=$(awk '{ print $5 }' "$D/$k.pts" | sort -g | awk '{ a[NR] = $1 } END {
        printf "%9.4f %9.4f", a[NR], NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }')
    printf '%-9s %13s %8s %10s %s\n' $k "$n" "$cpu" "$wall" "$se"
done
echo
echo "per point: f0 rho_M motor | fixed n, rel. s.e. | adaptive n, rel. s.e."
paste -d' ' "$D/fixed.pts" "$D/adaptive.pts" | awk '{ printf "  %-6s %-6s %-10s | %3d %7s | %3d %7s\n",
    $1, $2, $3, $4, $5, $9, $10 }'
