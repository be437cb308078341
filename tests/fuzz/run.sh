#!/bin/sh
# tests/fuzz/run.sh SECONDS | regress - the libFuzzer targets of build/fuzz/ (make fuzz-build).
#   SECONDS: each target that long from its seed corpus (tests/fuzz/corpus_*) plus what earlier
#            runs found (build/fuzz/corpus_*), with its dictionary, a 2 GB RSS cap and a 60 s
#            per-input timeout (a hang is a finding; the largest legal grid, 100000 points,
#            takes 5-10 s under the sanitizers); prints the executions and the outcome.
#   regress: every input of tests/fuzz/regress/ (crashes found earlier) and of the seed corpora
#            once through both targets; any crash, leak or hang fails.
# Exit status 1 if any target found something (its input is left in build/fuzz/crash-*).
set -u
cd "$(dirname "$0")/../.."
B=build/fuzz
fail=0
if [ "${1:-}" = regress ]; then
    for t in job realize_args; do
        case $t in job) c=tests/fuzz/corpus_job ;; *) c=tests/fuzz/corpus_args ;; esac
        n=$(ls tests/fuzz/regress/ $c | wc -l)
        if $B/fuzz_$t -runs=0 -timeout=60 -rss_limit_mb=2048 -close_fd_mask=2 tests/fuzz/regress $c >$B/regress_$t.log 2>&1; then
            echo "ok   fuzz_$t: $(ls tests/fuzz/regress | wc -l) regression inputs and the seed corpus, no crash"
        else
            echo "FAIL fuzz_$t on a regression input:"; tail -n 30 $B/regress_$t.log; fail=1
        fi
    done
    exit $fail
fi
secs=${1:-60}
for t in job realize_args; do
    case $t in job) seeds=tests/fuzz/corpus_job; dict=tests/fuzz/job.dict ;;
               *) seeds=tests/fuzz/corpus_args; dict=tests/fuzz/args.dict ;; esac
    work=$B/corpus_$t
    mkdir -p "$work"
    log=$B/fuzz_$t.log
    start=$(date +%s)
    $B/fuzz_$t -max_total_time="$secs" -timeout=60 -rss_limit_mb=2048 -max_len=4096 \
        -dict="$dict" -close_fd_mask=2 -artifact_prefix="$B/crash-$t-" -print_final_stats=1 \
        "$work" "$seeds" tests/fuzz/regress >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)
    if [ $rc -eq 0 ]; then
        echo "ok   fuzz_$t: ${execs:-?} executions in $(( $(date +%s) - start )) s, $cov, no crash ($log)"
    else
        echo "FAIL fuzz_$t: exit $rc after ${execs:-?} executions ($log):"
        grep -E 'ERROR|SUMMARY|Test unit written|artifact' "$log" | head -n 10
        fail=1
    fi
done
exit $fail
