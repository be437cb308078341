#!/bin/sh
# tests/run_all.sh [-j N] FLAVOUR:TEST... - runs the tests, N at a time (default: the number of
# CPUs), and prints one line per test in the order given (as soon as it and every test before
# it have finished) with its wall and CPU seconds, the last 30 lines of the log of each that
# failed, and a closing line "N passed, N failed". Exit status 1 if any failed. Run from the
# repository root.
#
# FLAVOUR is a build tree (build, build/asan) holding motornet and tests/; TEST is a file name
# in tests/: check_*.sh runs with sh and MOTORNET=FLAVOUR/motornet, test_* is the program
# FLAVOUR/tests/test_*; both with MOTORNET_ASAN=1 in a tree built with sanitizers (asan in its
# name). A new kind of test is a line in run_one's case. Each test's output goes to
# FLAVOUR/tests/TEST.log.
set -u

# run_one FLAVOUR:TEST: runs it and writes its exit status, wall and CPU seconds to its .result
# file.
run_one() {
    flavour=${1%%:*} name=${1#*:}
    log=$flavour/tests/$name.log
    rm -f "$log.result"
    # MOTORNET_ASAN=1 tells the tests that shrink their runs under sanitizers
    case $flavour in *asan*) MOTORNET_ASAN=1 ;; *) MOTORNET_ASAN= ;; esac
    export MOTORNET_ASAN
    start=$(date +%s)
    case $name in
    *.sh) MOTORNET=$flavour/motornet sh "tests/$name" ;;
    *) "$flavour/tests/$name" ;;
    esac >"$log" 2>&1 </dev/null
    rc=$?
    # the CPU seconds of the test (user + system of this shell's children): the wall seconds
    # depend on the load of the machine, these do not
    # (`times` in this shell, not in a $(...) subshell, which has no children)
    times >"$log.times"
    cpu=$(awk 'NR == 2 { gsub(/[ms]/, " "); printf "%.0f", 60 * $1 + $2 + 60 * $3 + $4 }' "$log.times")
    rm -f "$log.times"
    echo "$rc $(($(date +%s) - start)) $cpu" >"$log.tmp" && mv "$log.tmp" "$log.result"
}

if [ "${1:-}" = --one ]; then
    run_one "$2"
    exit 0
fi
jobs=$(nproc 2>/dev/null || echo 2)
if [ "${1:-}" = -j ]; then
    jobs=$2
    shift 2
fi
for spec in "$@"; do
    mkdir -p "${spec%%:*}/tests"
    rm -f "${spec%%:*}/tests/${spec#*:}.log.result"
done
printf '%s\n' "$@" | xargs -P "$jobs" -n 1 sh "$0" --one &
runner=$!

pass=0 fail=0 failed=
for spec in "$@"; do
    flavour=${spec%%:*} name=${spec#*:}
    log=$flavour/tests/$name.log
    while [ ! -e "$log.result" ] && kill -0 $runner 2>/dev/null; do sleep 1; done
    if [ -e "$log.result" ]; then read -r rc secs cpu <"$log.result"; else rc=lost secs=0 cpu=0; fi
    if [ "$rc" = 0 ]; then
        pass=$((pass + 1)) status=ok
    else
        fail=$((fail + 1)) status=FAIL failed="$failed $spec"
    fi
    printf '%-4s %-11s %-24s %4ss wall %4ss CPU  (%s)\n' $status "$flavour" "$name" "$secs" "$cpu" \
        "$log"
    if [ $status = FAIL ]; then tail -n 30 "$log"; fi
done
wait $runner
echo "$pass passed, $fail failed"
[ $fail -eq 0 ] || { echo "failed:$failed"; exit 1; }
