#!/bin/sh
# check_realize.sh - `motornet realize` from the outside, with $MOTORNET (the binary under
# test): every bad parameter gives a message naming it on stderr, nothing on stdout and a
# non-zero exit; the same parameters and seed give byte-identical JSON in two processes
# (only the timing "wall_s" stripped); the JSON carries the keys of issues 2 and 3, and
# relax_fallback when newton continued a relaxation.
# Run from the repository root.
set -u
: "${MOTORNET:?set MOTORNET to the motornet binary}"
M=$MOTORNET
T=$(mktemp -d /tmp/motornet_check_realize.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

# bad ARGS NAME: realize with ARGS must fail, say NAME on stderr and print nothing on stdout.
bad_param() {
    args=$1 name=$2
    # shellcheck disable=SC2086 # ARGS is a word list on purpose
    $M realize --W 8 $args --json >"$T/out" 2>"$T/err"
    rc=$?
    if [ $rc -eq 0 ]; then
        bad "[$args] exited 0"
    elif ! grep -q -- "$name" "$T/err"; then
        bad "[$args] exit $rc, but stderr does not name '$name': $(cat "$T/err")"
    elif [ -s "$T/out" ]; then
        bad "[$args] printed on stdout: $(head -c 200 "$T/out")"
    else
        ok "[$args] exit $rc: $(cat "$T/err")"
    fi
}

bad_param "--f0 1.5" f0
bad_param "--f0 1.0000001" f0
bad_param "--f0 -0.01" f0
bad_param "--Q 1" Q
bad_param "--Q 1.5" Q
bad_param "--Q -0.1" Q
bad_param "--W 9" W
bad_param "--W 6" W
bad_param "--W 0" W
bad_param "--W -8" W
bad_param "--W 8.5" W
bad_param "--kappa -1e-3" kappa
bad_param "--rho-m -0.1" rho
bad_param "--kappa nan" kappa
bad_param "--Q NaN" Q
bad_param "--f0 inf" f0
bad_param "--kappa -inf" kappa
bad_param "--rho-m 1e999" rho
bad_param "--kappa abc" kappa
bad_param "--Q 0.2x" Q
bad_param "--seed -1" seed
bad_param "--seed x" seed
bad_param "--gamma nan" gamma
bad_param "--ftol 0" ftol
bad_param "--ftol -1" ftol
bad_param "--perturb -1" perturb
bad_param "--subdiv 0" n_sub
bad_param "--motor nope" motor
bad_param "--bogus 1" bogus
bad_param "--Kappa 1" Kappa
bad_param "--ramp 1:0.1:5" ramp
bad_param "--ramp 0:1:5:log" ramp
bad_param "--ramp 0.01:1:0" ramp
bad_param "--ramp 0.01:1:2.5" ramp
bad_param "--ramp 0.01:1" ramp
bad_param "--ramp a:b:c" ramp
bad_param "--ramp 0.01:1:5:cubic" ramp
bad_param "--method nope" method
bad_param "--method" method
bad_param "--measure linear,bogus" measure
bad_param "--method trust --fallback newtn" fallback

# Determinism: two processes, same parameters and seed (motors, a ramp, the non-affine
# field; and a passive cg run), identical JSON once the wall time is gone.
strip_wall() { sed 's/"wall_s": [^,}]*//' "$1"; }
det() {
    # shellcheck disable=SC2086
    $M realize $1 --json >"$T/a.json" 2>"$T/a.err" &&
        $M realize $1 --json >"$T/b.json" 2>"$T/b.err"
    if [ $? -ne 0 ]; then
        bad "determinism [$1]: exit non-zero: $(cat "$T/a.err" "$T/b.err")"
    elif ! grep -q '"wall_s"' "$T/a.json"; then
        bad "determinism [$1]: no wall_s key"
    elif [ "$(strip_wall "$T/a.json")" != "$(strip_wall "$T/b.json")" ]; then
        bad "determinism [$1]: JSON differs: $(diff "$T/a.json" "$T/b.json" | head -5)"
    else
        ok "determinism [$1]: $(wc -c <"$T/a.json") identical bytes"
    fi
}
det "--W 10 --Q 0.25 --kappa 1e-3 --seed 3 --rho-m 0.1 --f0 0.05 --measure linear,nonaffine --field --ramp 0.01:0.1:3"
det "--W 10 --Q 0.25 --kappa 1e-3 --seed 4 --rho-m 0.1 --f0 0.02 --motor restlength --method cg"
det "--W 12 --Q 0.25 --kappa 1e-3 --seed 5 --no-relax"

# keys FILE KEY...: every KEY is in the JSON object of FILE (checked by a JSON parser).
keys() {
    f=$1; shift
    python3 - "$f" "$@" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
missing = [k for k in sys.argv[2:] if k not in d]
if missing:
    print("missing: " + " ".join(missing))
    sys.exit(1)
EOF
}
STATE_KEYS="W Q kappa rho_m f0 motor motor_eps seed gamma area n_nodes n_bonds n_bend n_crosslinks
n_motors energy energy_stretch energy_bend energy_motor sigma folded_fraction"
RELAXED_KEYS="G G_fd G0 G_aff Gamma iterations evaluations max_force converged stop_reason wall_s"

# shellcheck disable=SC2086
if $M realize --W 16 --Q 0.25 --kappa 1e-3 --seed 3 --rho-m 0.061 --f0 0.01 --no-relax \
    --json >"$T/nr.json" 2>"$T/nr.err" && msg=$(keys "$T/nr.json" $STATE_KEYS); then
    ok "--no-relax: every key of the unrelaxed state"
else
    bad "--no-relax: $msg $(cat "$T/nr.err")"
fi
# shellcheck disable=SC2086
if $M realize --W 10 --Q 0.25 --kappa 1e-3 --seed 3 --measure linear,nonaffine \
    --ramp 0.01:0.1:3:lin --json >"$T/r.json" 2>"$T/r.err" &&
    msg=$(keys "$T/r.json" $STATE_KEYS $RELAXED_KEYS curve sigma_c); then
    ok "relaxed with a ramp: every key of the state and of the measurements"
else
    bad "relaxed with a ramp: $msg $(cat "$T/r.err")"
fi

# Fallback: trust capped at 100 iterations (it needs 160 on this network) stops max_iter; newton
# goes on from there and converges, and the JSON says so; with --fallback none it stops, and
# without a fallback the key is absent (the output of such runs is what it was before).
FB="--W 16 --Q 0.25 --kappa 1e-3 --seed 1 --rho-m 0.061 --f0 0.01 --motor-span segment --method trust --max-iter 100 --measure none"
# shellcheck disable=SC2086
$M realize $FB >"$T/fb.json" && $M realize $FB --fallback none >"$T/fbn.json" &&
    fb=$(python3 -c 'import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
print(a["stop_reason"], a["converged"], a.get("relax_fallback"), a["iterations"], a["max_force"] <= 1e-9,
      b["stop_reason"], b.get("relax_fallback"), b["iterations"])' "$T/fb.json" "$T/fbn.json")
[ "${fb:-}" = "converged True 1 164 True max_iter None 100" ] &&
    ok "trust at its cap continued by newton: $fb" || bad "fallback JSON: ${fb:-}"

echo "check_realize: $fails failed"
[ $fails -eq 0 ]
