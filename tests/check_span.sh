#!/bin/sh
# check_span.sh - the motor span axis at the CLI: `--motor-span segment` (and the default)
# reproduce, key by key and to the last bit, the JSON that motornet printed before the span
# existed (tests/golden/span_segment/N.json, written by commit 667e59e (main + structure, before the span) from the arguments on
# line N of args.txt: both motor models, n_sub 2..4, ramps, sheared states); bad spans fail.
# The minimum-norm linear response (branch nullmodes: zero modes projected out of H^+ E_ug)
# rewrote them: G, G0, sigma_c and the curve's K moved by 3e-11 to 2.4e-7 relative (set 5's
# G by 5.4e-5), Gamma and the field of set 1 by 25 %; every other key is still 667e59e's.
check_name=span
. tests/lib.sh
G=tests/golden/span_segment
i=0
while read -r args; do
    i=$((i + 1))
    for span in default segment; do
        extra=""
        [ $span = segment ] && extra="--motor-span segment"
        # shellcheck disable=SC2086
        if ! "$M" realize $args $extra >"$T/$i.$span.json" 2>"$T/err"; then
            bad "realize $args $extra: $(cat "$T/err")"
            continue
        fi
        if python3 - "$G/$i.json" "$T/$i.$span.json" <<'PY'; then
import json, sys
old, new = (json.load(open(p)) for p in sys.argv[1:3])
bad = []
def cmp(a, b, path):
    if isinstance(a, dict):
        for k in a:
            if k == "wall_s":
                continue
            if k not in b:
                bad.append(path + k + " missing")
            else:
                cmp(a[k], b[k], path + k + ".")
    elif isinstance(a, list):
        if len(a) != len(b):
            bad.append(path + " length")
        for k, (x, y) in enumerate(zip(a, b)):
            cmp(x, y, path + str(k) + ".")
    elif a != b or type(a) != type(b):
        bad.append("%s %r != %r" % (path, a, b))
cmp(old, new, "")
if new.get("motor_span") != "segment" or new.get("motor_length_mean") not in (1, None):
    bad.append("motor_span %r motor_length_mean %r" % (new.get("motor_span"), new.get("motor_length_mean")))
if bad:
    print("; ".join(bad[:5]))
sys.exit(1 if bad else 0)
PY
            ok "set $i ($span): every key of the golden JSON identical"
        else
            bad "set $i ($span) differs from $G/$i.json"
        fi
    done
done <"$G/args.txt"

# A campaign over both spans: the segment point keeps the canonical text such a point had
# before the span existed (hash b5a4fad91c7308a6, pinned by test_job), the strand point gets
# its own; the store records the span and the strand results; a rerun adds and runs nothing.
cat >"$T/span.yaml" <<'EOF2'
W: 16
kappa: 1e-3
rho_M: 0.061
f0: 0.01
motor_span: [segment, strand]
EOF2
if "$M" run "$T/span.yaml" --db "$T/span.db" --quiet >"$T/run.out" 2>&1; then
    got=$(q "$T/span.db" "SELECT group_concat(motor_span || '=' || hash, ' ') FROM (SELECT * FROM points ORDER BY id)")
    case $got in
    "segment=b5a4fad91c7308a6 strand="*) ok "point hashes: $got" ;;
    *) bad "point hashes: $got" ;;
    esac
    res=$(q "$T/span.db" "SELECT group_concat(p.motor_span || ':' || (s.motor_length_mean = 1) || ':' || (s.folded_m2 IS NULL), ' ') FROM results s JOIN realizations r ON r.id = s.realization_id JOIN points p ON p.id = r.point_id ORDER BY p.id")
    [ "$res" = "segment:1:1 strand:0:0" ] && ok "results: segment mean span 1 (no m = 2 motors), strand longer ($res)" ||
        bad "results columns: $res"
    "$M" run "$T/span.yaml" --db "$T/span.db" >"$T/rerun.out" 2>&1
    grep -q "0 new points, 0 new realizations" "$T/rerun.out" && ok "a rerun adds nothing" ||
        bad "rerun: $(cat "$T/rerun.out")"
else
    bad "run: $(cat "$T/run.out")"
fi

if "$M" realize --motor-span rope >/dev/null 2>"$T/err"; then
    bad "--motor-span rope accepted"
elif grep -q "motor-span must be segment or strand (got 'rope')" "$T/err"; then
    ok "--motor-span rope is refused with a message"
else
    bad "--motor-span rope: unexpected message: $(cat "$T/err")"
fi
[ "$fails" -eq 0 ]
