#!/bin/sh
# Runs the test binaries given as arguments and then every tests/check_*.sh script (which use
# $MOTORNET), and prints one closing line "N passed, N failed". Exit status 1 if any failed.
dir=$1; shift
pass=0; fail=0; failed=""
for t in "$@" tests/check_*.sh; do
    [ -e "$t" ] || continue
    case $t in *.sh) cmd="sh $t" ;; *) cmd=$t ;; esac
    log=$dir/$(basename "$t").log
    mkdir -p "$dir"
    start=$(date +%s)
    if $cmd >"$log" 2>&1; then
        pass=$((pass + 1)); status=ok
    else
        fail=$((fail + 1)); status=FAIL; failed="$failed $t"
    fi
    printf '%-4s %-40s %3ss  (%s)\n' "$status" "$(basename "$t")" "$(( $(date +%s) - start ))" "$log"
    [ $status = FAIL ] && tail -n 30 "$log"
done
echo "tests in $dir ($MOTORNET):"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ] || { echo "failed:$failed"; exit 1; }
