#!/bin/sh
# check_fuzz_regress.sh - the fuzzers' findings as regression tests of `make check`, on
# $MOTORNET (so also under ASan + UBSan in the sanitizer pass): every tests/fuzz/regress/job-*
# input through `motornet validate` and every args-* input (arguments one per line) through
# `motornet realize ARGS --help` (parses all of them, runs nothing). Each must end within 30 s
# of CPU time (ulimit -t: a loaded machine does not make it fail; a 10 min wall timeout only
# against a hang) with status 0 or 2, a message for 2, and no crash or sanitizer report. `make fuzz-regress`
# replays the same inputs (and the seed corpora) through the libFuzzer targets themselves.
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
R=$(dirname "$0")/fuzz/regress
T=$(mktemp -d /tmp/motornet_fuzz_regress.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0 n=0
# run ARGS: the command under the CPU limit (killed past it: exit 137, or 152 by SIGXCPU)
run() { (ulimit -t 30 && exec timeout 600 "$@"); }
for f in "$R"/*; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    case $(basename "$f") in
        job-*) run "$MOTORNET" validate "$f" >"$T/out" 2>"$T/err" ;;
        args-*) # one argument per line (an empty last line is no argument)
            set --
            while IFS= read -r a || [ -n "$a" ]; do set -- "$@" "$a"; done <"$f"
            run "$MOTORNET" realize "$@" --help >"$T/out" 2>"$T/err" ;;
        *) echo "FAIL $f: name it job-* or args-*"; fails=$((fails + 1)); continue ;;
    esac
    rc=$?
    if [ $rc -eq 124 ] || [ $rc -eq 137 ] || [ $rc -eq 152 ]; then
        echo "FAIL $(basename "$f"): still running after 30 CPU s (or 10 min)"; fails=$((fails + 1))
    elif grep -Eq "Sanitizer|runtime error" "$T/err" || { [ $rc -ne 0 ] && [ $rc -ne 2 ]; } ||
        { [ $rc -eq 2 ] && ! [ -s "$T/err" ]; }; then
        echo "FAIL $(basename "$f"): exit $rc"; head -n 20 "$T/err"; fails=$((fails + 1))
    else
        echo "ok   $(basename "$f"): exit $rc $(head -c 100 "$T/err" | head -n 1)"
    fi
done
echo "$n regression inputs, $fails failed"
[ $fails -eq 0 ]
