#!/bin/sh
# check_span.sh - the motor span axis at the CLI: `--motor-span segment` reproduces, key by
# key and to the last bit, the JSON that motornet printed before the span existed (tests/golden/span_segment/N.json, written by commit 667e59e (main + structure, before the span) from the arguments on
# line N of args.txt: both motor models, n_sub 2..4, ramps, sheared states); bad spans fail.
# The minimum-norm linear response (branch nullmodes: zero modes projected out of H^+ E_ug)
# rewrote them: G, G0, sigma_c and the curve's K moved by 3e-11 to 2.4e-7 relative (set 5's
# G by 5.4e-5), Gamma and the field of set 1 by 25 %; every other key is still 667e59e's.
# The arguments name newton and --g-rtol 0 (relax to ftol), the relaxer settings these files
# were written with (a default does not rewrite what named settings print). The default span is
# strand: realize without --motor-span prints what --motor-span strand prints; a job with
# motors that names no motor_span gets a notice from validate, and run refuses it on a
# campaign made with segment points (exit 2, the store's bytes unchanged).
check_name=span
. tests/lib.sh
G=tests/golden/span_segment
i=0
while read -r args; do
    i=$((i + 1))
    for span in default strand; do # the default is strand's JSON (but wall_s)
        # shellcheck disable=SC2086
        "$M" realize $args $([ $span = strand ] && echo --motor-span strand) |
            sed 's/"wall_s": [^,}]*//' >"$T/$i.$span.txt"
    done
    cmp -s "$T/$i.default.txt" "$T/$i.strand.txt" && grep -q '"motor_span": "strand"' "$T/$i.default.txt" &&
        ok "set $i (default): the JSON of --motor-span strand" || bad "set $i: the default is not strand's JSON"
    for span in segment; do
        extra="--motor-span segment"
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
relax: {method: newton}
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
    # Without relax.method the job gets the default relaxer (trust): the method is a budget,
    # not part of a point, so the points made with newton stay the job's points.
    mkdir -p "$T/n" && grep -v '^relax:' "$T/span.yaml" >"$T/n/span.yaml"
    "$M" validate "$T/n/span.yaml" --db "$T/span.db" >"$T/val.out" 2>&1
    grep -q "0 of the 2 points and 0 of the 2 realizations would be new" "$T/val.out" &&
        ok "the default relaxer changed, the points did not: $(grep 'would be new' "$T/val.out")" ||
        bad "validate without relax.method: $(cat "$T/val.out")"
else
    bad "run: $(cat "$T/run.out")"
fi

# The default span and the stores made with segment: a job with motors that names no span gets
# validate's notice (a job naming it, or without motors, none); on a campaign of segment points
# run refuses it, naming the file and the key that keeps the campaign, and writes nothing.
mkdir -p "$T/d"
printf 'name: old\nW: 16\nkappa: 1e-3\nrho_M: 0.061\nf0: [0, 0.01]\nrealizations: 1\n' >"$T/d/unnamed.yaml"
{ cat "$T/d/unnamed.yaml"; echo "motor_span: segment"; } >"$T/d/segment.yaml"
"$M" validate "$T/d/unnamed.yaml" >"$T/d/val.out" 2>&1
grep -q "^notice: $T/d/unnamed.yaml names no motor_span, so its motors span strands (motor_span: strand, the default); 'motor_span: segment' chooses" "$T/d/val.out" &&
    ok "validate: notice on a job with motors without motor_span" || bad "validate notice: $(cat "$T/d/val.out")"
"$M" validate "$T/d/segment.yaml" >"$T/d/val2.out" 2>&1
printf 'W: 16\nf0: 0\nrealizations: 1\n' >"$T/d/passive.yaml"
"$M" validate "$T/d/passive.yaml" >>"$T/d/val2.out" 2>&1
grep -q notice "$T/d/val2.out" && bad "notice on a job naming its span or without motors: $(cat "$T/d/val2.out")" ||
    ok "validate: no notice on a job naming motor_span or without motors"
"$M" run "$T/d/segment.yaml" --db "$T/d/old.db" --quiet 2>"$T/d/err" || bad "run segment.yaml: $(cat "$T/d/err")"
cp "$T/d/old.db" "$T/d/before.db"
"$M" run "$T/d/unnamed.yaml" --db "$T/d/old.db" >"$T/d/run.out" 2>&1
rc=$?
[ $rc -eq 2 ] && cmp -s "$T/d/old.db" "$T/d/before.db" &&
    grep -q "$T/d/unnamed.yaml: names no motor_span, so its motors span strands (the default), but the campaign 'old' in $T/d/old.db has 2 points with motor_span segment (the default before): add 'motor_span: segment' to $T/d/unnamed.yaml to keep the campaign" "$T/d/run.out" &&
    ok "run refuses a job without motor_span on a segment campaign (exit 2, the store unchanged)" ||
    bad "run without motor_span on a segment campaign: exit $rc: $(cat "$T/d/run.out")"
"$M" run "$T/d/segment.yaml" --db "$T/d/old.db" >"$T/d/rerun.out" 2>&1 &&
    grep -q "0 new points, 0 new realizations" "$T/d/rerun.out" &&
    ok "with motor_span: segment the campaign is the same" || bad "rerun segment.yaml: $(cat "$T/d/rerun.out")"

if "$M" realize --motor-span rope >/dev/null 2>"$T/err"; then
    bad "--motor-span rope accepted"
elif grep -q "motor-span must be segment or strand (got 'rope')" "$T/err"; then
    ok "--motor-span rope is refused with a message"
else
    bad "--motor-span rope: unexpected message: $(cat "$T/err")"
fi
[ "$fails" -eq 0 ]
