#!/bin/sh
# check_cli.sh - the command line around the store, with $MOTORNET: validate refuses a rho_M
# whose motors do not fit the networks, at the value's FILE:LINE:COL, every such value in one
# pass, and reports the independent mistakes of a file in one pass; run records such a parameter error failed once and never retries it, and counts
# realizations, not attempts; --version; did-you-mean for unknown options and commands; a
# clean end of a runner leaves no DB.lock; drop deletes a campaign and is refused while a
# runner holds the store; the JSON of draw and realize parses, file names escaped. Run from the
# repository root.
set -u
check_name=check_cli
. tests/lib.sh
cat >"$T/rho.yaml" <<'YAML'
name: rho
W: 8
Q: 0.25
kappa: 1e-3
rho_M: [0.2, 5, 9]
f0: 0.01
motor_span: segment
realizations: 2
measure: [linear]
YAML
"$M" validate "$T/rho.yaml" >"$T/v.out" 2>"$T/v.err"; rc=$?
[ $rc = 2 ] && [ "$(wc -l <"$T/v.err")" = 2 ] &&
    grep -q "^$T/rho.yaml:5:14: rho_M = 5 asks for 277 motors (motor_span: segment) but realization [01] (seed [0-9]*) of W = 8, Q = 0.25 has only [0-9]* segments between two crosslinks: at most rho_M = 0\.[0-9]* fits every realization of that span$" "$T/v.err" &&
    grep -q "^$T/rho.yaml:5:17: rho_M = 9 asks for 499 motors" "$T/v.err" &&
    ok "validate: rho_M = 5 and 9 refused at their FILE:LINE:COL in one pass, exit 2" ||
    { bad "validate rho_M = 5: exit $rc"; cat "$T/v.err"; }
# the bound it prints is exact: that rho_M validates, 3 % more (one motor more at W = 8) does not
fit=$(sed -n 's/.*at most rho_M = \([0-9.]*\) fits.*/\1/p' "$T/v.err" | head -1)
sed "s/^rho_M: .*/rho_M: $fit/" "$T/rho.yaml" >"$T/fit.yaml"
over=$(awk -v f="$fit" 'BEGIN { printf "%.4g", f * 1.03 }')
sed "s/^rho_M: .*/rho_M: $over/" "$T/rho.yaml" >"$T/over.yaml"
"$M" validate "$T/fit.yaml" >/dev/null 2>&1 && ! "$M" validate "$T/over.yaml" >/dev/null 2>&1 &&
    ok "validate: rho_M = $fit (the bound printed) fits, $over does not" || bad "the bound $fit / $over"
"$M" validate "$T/fit.yaml" --threads 1 >"$T/v1.out" 2>&1
grep -q "about .* on 1 thread (a rough" "$T/v1.out" && grep -q "MB on 1 thread$" "$T/v1.out" &&
    ! grep -q "1 threads" "$T/v1.out" && ok "validate --threads 1: '1 thread'" || { bad "1 thread"; cat "$T/v1.out"; }

# six independent mistakes: all six reported in one pass, in file order of the checks
printf 'name: multi\nW: 16\nQ: 1.5\nkapa: 1e-3\nf0: [0.01, abc]\nrealizations: 0\nmeasure: [linaer]\nperturb: -1\n' >"$T/multi.yaml"
"$M" validate "$T/multi.yaml" 2>"$T/m.err" >/dev/null; rc=$?
[ $rc = 2 ] && [ "$(wc -l <"$T/m.err")" = 6 ] &&
    grep -qx "$T/multi.yaml:4:1: unknown key 'kapa' (did you mean 'kappa'?)" "$T/m.err" &&
    grep -qx "$T/multi.yaml:3:4: Q: 1.5 is out of range (0 <= Q < 1)" "$T/m.err" &&
    grep -qx "$T/multi.yaml:5:12: f0: expected a number, got 'abc'" "$T/m.err" &&
    grep -qx "$T/multi.yaml:6:15: realizations: 0 is out of range (1 <= realizations <= 1000000)" "$T/m.err" &&
    grep -qx "$T/multi.yaml:7:11: unknown measurement 'linaer' (did you mean 'linear'?)" "$T/m.err" &&
    grep -q "^$T/multi.yaml:8:10: perturb: -1 is out of range" "$T/m.err" &&
    ok "validate: 6 mistakes of one file reported in one pass" || { bad "multi: exit $rc"; cat "$T/m.err"; }

# a kappa axis below the range the linear response resolves: refused with the setting that
# resolves it (measure_linear_check, the rule realize applies too), exit 2
printf 'name: low\nW: 16\nkappa: [1e-9, 1e-3]\nrealizations: 1\n' >"$T/low.yaml"
printf 'name: flop\nW: 16\nkappa: 0\nrealizations: 1\n' >"$T/flop.yaml"
"$M" validate "$T/low.yaml" 2>"$T/l.err" >/dev/null; rc=$?
"$M" validate "$T/flop.yaml" 2>"$T/f.err" >/dev/null; rc2=$?
[ $rc = 2 ] && grep -q "kappa 1e-09: the linear response resolves kappa >= 1e-08 at W = 16" "$T/l.err" &&
    [ $rc2 = 2 ] && grep -q "kappa 0 needs ftol <= 1e-11" "$T/f.err" &&
    ok "validate: kappa 1e-9 and kappa 0 at ftol 1e-9 refused, naming kappa >= 1e-8 and ftol <= 1e-11" ||
    { bad "low kappa: exit $rc, $rc2"; cat "$T/l.err" "$T/f.err"; }

"$M" run "$T/rho.yaml" --db "$T/r.db" --threads 2 >"$T/r.out" 2>"$T/r.err"; rc=$?
st=$(q "$T/r.db" "SELECT group_concat(p.rho_m || ':' || r.status || ':' || r.attempts, ' ') FROM realizations r
                  JOIN points p ON p.id = r.point_id ORDER BY r.id")
[ $rc = 3 ] && [ "$st" = "0.2:done:1 0.2:done:1 5.0:failed:1 5.0:failed:1 9.0:failed:1 9.0:failed:1" ] &&
    [ "$(q "$T/r.db" "SELECT count(*) FROM realizations WHERE failure = 'parameter' AND error LIKE 'rho_m = % asks for % motors%'")" = 4 ] &&
    grep -q "stay failed: 4 on their parameters (never retried)" "$T/r.err" &&
    ok "run: the parameter errors are failed after 1 attempt each, with the message, exit 3" ||
    { bad "run rho.yaml: exit $rc, $st"; cat "$T/r.err"; }
grep -q "^this run: 6 realizations (6 attempts)" "$T/r.err" && grep -q "^progress: 2/6 done (33%), 4 failed" "$T/r.err" &&
    ok "run: progress and the closing line count realizations (2 done, 4 failed of 6)" || { bad "run counts:"; cat "$T/r.err"; }
"$M" run "$T/rho.yaml" --db "$T/r.db" --threads 2 >/dev/null 2>"$T/r2.err"
[ "$(q "$T/r.db" "SELECT max(attempts) FROM realizations")" = 1 ] && grep -q "^0 done\|^2 done, 0 to run" "$T/r2.err" &&
    ok "run again: the parameter errors are not retried (nothing to run)" || { bad "rerun retried:"; cat "$T/r2.err"; }
[ ! -e "$T/r.db.lock" ] && ok "no DB.lock left after the runner ended" || bad "DB.lock left behind"

# draw --db: a stored realization with its own parameters and seed gives the stored G exactly
(cd "$T" && "$M" draw --db r.db --realization 1 --out d1.svg >d1.json 2>d1.err) || bad "draw --realization 1"
g=$(sed -n 's/.*"G": \([^,]*\),.*/\1/p' "$T/d1.json")
[ -n "$g" ] && [ "$(q "$T/r.db" "SELECT G = $g FROM results WHERE realization_id = 1")" = 1 ] &&
    grep -q "^motornet draw: realization 1 (point 1, idx 0, seed [0-9]*) of campaign 'rho'" "$T/d1.err" &&
    ok "draw --db --realization 1: G = $g, the stored value to the last bit" || { bad "draw --db: '$g'"; cat "$T/d1.err"; }
(cd "$T" && "$M" draw --db r.db --point 1 --idx 1 --out d2.svg --no-png >d2.json 2>/dev/null) || bad "draw --point --idx"
g2=$(sed -n 's/.*"G": \([^,]*\),.*/\1/p' "$T/d2.json")
[ -n "$g2" ] && [ "$(q "$T/r.db" "SELECT G = $g2 FROM results s JOIN realizations r ON r.id = s.realization_id WHERE r.point_id = 1 AND r.idx = 1")" = 1 ] &&
    ok "draw --db --point 1 --idx 1: the stored G" || bad "draw --point 1 --idx 1: '$g2'"
# every caption line fits the 792 px picture (at most 111 characters of 12 px sans-serif)
long=$(sed -n 's/^<text[^>]*>\(.*\)<\/text>$/\1/p' "$T/d1.svg" | awk 'length($0) > 111' | wc -l)
nt=$(grep -c '^<text' "$T/d1.svg")
[ "$long" = 0 ] && [ "$nt" -ge 3 ] && ok "draw: the caption wraps ($nt lines, none over 111 characters)" ||
    { bad "caption: $long long lines"; grep '^<text' "$T/d1.svg"; }
(cd "$T" && PATH=/nonexistent "$M" draw --db r.db --realization 1 --out d3.svg >d3.json 2>d3.err)
grep -q '^motornet draw: wrote no PNG: rsvg-convert is not installed' "$T/d3.err" && [ ! -e "$T/d3.png" ] &&
    grep -q '"png": null' "$T/d3.json" && ok "draw without rsvg-convert: says on stderr that it wrote no PNG" ||
    { bad "draw without rsvg-convert:"; cat "$T/d3.err"; }

# one owner of the ranges (realize_params_check): a job file and realize refuse the same bad
# value with the same message, the job file's at the value's FILE:LINE:COL
printf 'measure: [ramp]\nramp: {steps: 1}\nrelax: {ftol: -1}\nf0: 2\nQ: 1\nperturb: -1\n' >"$T/ranges.yaml"
"$M" validate "$T/ranges.yaml" 2>"$T/ranges.err" >/dev/null
same=0
for pair in "2:15|--measure ramp --ramp 1e-3:1:1" "3:15|--ftol -1" "4:5|--f0 2" \
    "5:4|--Q 1" "6:10|--perturb -1"; do
    "$M" realize ${pair#*|} 2>"$T/r1.err" >/dev/null
    want="$T/ranges.yaml:${pair%%|*}: $(sed 's/^motornet realize: //' "$T/r1.err")"
    grep -qxF "$want" "$T/ranges.err" && same=$((same + 1)) || echo "  not in the job's errors: $want"
done
[ $same = 5 ] && ok "the job file and realize refuse 5 bad values with the core's message" ||
    { bad "ranges: $same of 5 the same"; cat "$T/ranges.err"; }

# the JSON of draw and realize parses, a file name with a quote and a backslash included
(cd "$T" && "$M" draw --db r.db --realization 1 --out 'q"b\s.svg' --no-png >dq.json 2>/dev/null) || bad "draw --out 'q\"b\\s.svg'"
"$M" realize --W 8 --seed 2 --no-relax >"$T/rq.json" 2>/dev/null || bad "realize --no-relax"
if /usr/bin/python3 - "$T/dq.json" "$T/rq.json" <<'EOF'; then
import json, sys
d = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))
assert d["svg"] == 'q"b\\s.svg' and d["png"] is None, d
assert r["W"] == 8 and r["seed"] == 2 and r["method"] == "none", r
EOF
    ok "draw --out 'q\"b\\s.svg' and realize print JSON that parses, the file name intact"
else
    bad "JSON of draw or realize:"; cat "$T/dq.json" "$T/rq.json"
fi

# validate: the expanded axes, the estimate as h:mm:ss, and with --db what would be new
sed 's/^rho_M: .*/rho_M: [0.2, 0.3]/' "$T/rho.yaml" >"$T/ok.yaml"
"$M" validate "$T/ok.yaml" --db "$T/r.db" >"$T/v2.out" 2>&1 || bad "validate ok.yaml"
grep -qx "  rho_M      0.2, 0.3" "$T/v2.out" && grep -qx "  f0         0.01" "$T/v2.out" &&
    grep -qx "  motor_span segment" "$T/v2.out" &&
    grep -Eq "^estimated cost: [0-9]+:[0-5][0-9]:[0-5][0-9] CPU \(h:mm:ss\), about [0-9]+:[0-5][0-9]:[0-5][0-9] on" "$T/v2.out" &&
    grep -qx "in $T/r.db: 1 of the 2 points and 2 of the 4 realizations would be new" "$T/v2.out" &&
    ok "validate: axis values, h:mm:ss estimate, --db: 1 of 2 points (rho_M 0.3) and 2 of 4 realizations new" ||
    { bad "validate report:"; cat "$T/v2.out"; }

v=$("$M" --version)
echo "$v" | grep -Eq '^motornet [0-9a-f]{7}' && ok "--version: $v" || bad "--version: '$v'"
"$M" run --thread 2 "$T/rho.yaml" 2>"$T/e"; rc=$?
[ $rc = 2 ] && grep -qx "motornet run: unknown option '--thread' (did you mean '--threads'?)" "$T/e" &&
    ok "unknown option: did you mean '--threads'" || bad "did-you-mean option: $rc $(cat "$T/e")"
"$M" sumary 2>"$T/e"; rc=$?
[ $rc = 2 ] && grep -qx "motornet: unknown command 'sumary' (did you mean 'summary'?)" "$T/e" &&
    ok "unknown command: did you mean 'summary'" || bad "did-you-mean command: $rc $(cat "$T/e")"

# drop: refused while a runner holds the store, then deletes exactly that campaign
cat >"$T/slow.yaml" <<'YAML'
name: slow
W: 16
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0.02, 0.03]
realizations: 20
measure: [linear]
YAML
"$M" run "$T/slow.yaml" --db "$T/r.db" --threads 1 --quiet &
pid=$!
i=0
while [ $i -lt 100 ] && ! "$M" status --db "$T/r.db" 2>/dev/null | grep -q "^runner: pid $pid"; do sleep 0.1; i=$((i + 1)); done
"$M" drop --db "$T/r.db" rho >"$T/d.out" 2>"$T/d.err"; rc=$?
[ $rc = 1 ] && grep -q "another motornet run (pid $pid) is writing this database.*(nothing dropped)" "$T/d.err" &&
    [ "$(q "$T/r.db" "SELECT count(*) FROM campaigns WHERE name = 'rho'")" = 1 ] &&
    ok "drop refused while a runner holds the store (exit 1, nothing dropped)" || { bad "drop under a runner: $rc"; cat "$T/d.err"; }
kill -INT $pid
wait $pid
[ ! -e "$T/r.db.lock" ] && ok "no DB.lock left after an interrupted runner ended" || bad "DB.lock left after SIGINT"
nslow=$(q "$T/r.db" "SELECT count(*) FROM realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = 'slow'")
"$M" drop --db "$T/r.db" rho >"$T/d.out" 2>"$T/d.err"; rc=$?
[ $rc = 0 ] && grep -qx "dropped campaign 'rho' from $T/r.db: 3 points, 6 realizations, 2 results, 0 curve rows" "$T/d.out" &&
    [ "$(q "$T/r.db" "SELECT (SELECT count(*) FROM campaigns), (SELECT count(*) FROM points), (SELECT count(*) FROM realizations), (SELECT count(*) FROM submissions), (SELECT count(*) FROM campaign_rules), (SELECT count(*) FROM results WHERE realization_id NOT IN (SELECT id FROM realizations))")" = "1|2|$nslow|1|1|0" ] &&
    [ "$nslow" = 40 ] && [ "$(q "$T/r.db" "PRAGMA foreign_key_check")" = "" ] &&
    ok "drop: campaign 'rho' gone with its rows, 'slow' untouched ($nslow realizations)" || { bad "drop: $rc"; cat "$T/d.out" "$T/d.err"; }
"$M" drop --db "$T/r.db" rho 2>"$T/e"; rc=$?
[ $rc = 1 ] && grep -q "no campaign named 'rho'" "$T/e" && ok "drop of an absent campaign: exit 1" || bad "drop absent: $rc"
echo "$fails failed"
[ $fails -eq 0 ]
