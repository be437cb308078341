#!/bin/sh
# tests/valgrind.sh - `make check-valgrind`: one realization (motors, ramp, non-affinity, LAMMPS
# export) and a tiny campaign on two threads (then resumed, then `status`) under valgrind
# memcheck with --error-exitcode=1, --leak-check=full and definite/indirect leaks counted as
# errors; tests/valgrind.supp holds the one suppression (libgomp's pool threads, see there).
# Asserts the exit status (0; 2 for a bad job: valgrind's 1 marks its errors), "ERROR SUMMARY: 0 errors" and no lost bytes of any kind in every log.
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
case $MOTORNET in /*) M=$MOTORNET ;; *) M=$(pwd)/$MOTORNET ;; esac
S=$(cd "$(dirname "$0")" && pwd)/valgrind.supp
T=$(mktemp -d /tmp/motornet_valgrind.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
VG="valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect
    --show-leak-kinds=definite,indirect,possible --suppressions=$S --track-origins=yes"
check() { # name, expected exit status, then the command
    name=$1; want=$2; shift 2
    start=$(date +%s)
    $VG --log-file="$T/$name.vg" "$@" >"$T/$name.out" 2>"$T/$name.err"
    rc=$?
    summary=$(grep -h "ERROR SUMMARY" "$T/$name.vg" | sed 's/^==[0-9]*== //' | sort -u | tr '\n' ' ')
    if [ $rc -eq "$want" ] && ! grep -q "ERROR SUMMARY: [1-9]" "$T/$name.vg" &&
        ! grep -Eq "(definitely|indirectly|possibly) lost: [1-9]" "$T/$name.vg"; then
        echo "ok   $name under memcheck: exit $rc, $summary($(( $(date +%s) - start )) s)"
    else
        echo "FAIL $name under memcheck: exit $rc"; cat "$T/$name.vg" | head -n 60; tail -n 5 "$T/$name.err"
        fails=$((fails + 1))
    fi
}
cat >"$T/tiny.yaml" <<'YAML'
name: vg
W: 8
kappa: [1e-3, 1e-2]
rho_M: [0, 0.1]
f0: 0.01
realizations: 1
seed: 5
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.1, steps: 2}
YAML
check realize 0 "$M" realize --W 8 --Q 0.25 --kappa 1e-3 --seed 3 --rho-m 0.1 --f0 0.01 \
    --ramp 0.01:0.1:2 --measure linear,nonaffine --field --export-lammps "$T/net.data" --json
grep -q '"converged": true' "$T/realize.out" && echo "ok   realize printed its JSON" ||
    { echo "FAIL realize output"; fails=$((fails + 1)); }
check run 0 "$M" run "$T/tiny.yaml" --db "$T/t.db" --threads 2 --quiet
[ "$(sqlite3 "$T/t.db" "SELECT count(*) FROM realizations WHERE status = 'done'")" = 4 ] &&
    echo "ok   the campaign's 4 realizations are done" || { echo "FAIL campaign not done"; fails=$((fails + 1)); }
check resume 0 "$M" run "$T/tiny.yaml" --db "$T/t.db" --threads 2
check status 0 "$M" status --db "$T/t.db"
check validate 0 "$M" validate "$T/tiny.yaml"
check bad_job 2 "$M" validate "$(dirname "$0")/bad_jobs/zip_length.yaml"
echo "valgrind: $fails failed"
[ $fails -eq 0 ]
