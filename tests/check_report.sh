#!/bin/sh
# check_report.sh - `motornet report` with $MOTORNET, on the quick campaign and a two-span
# adaptive campaign made here: the pages open in headless Chromium from file:// with no
# console error, no failed or network load, every image shown and every link resolving
# (tests/browser/check_pages.mjs); the point table shows the numbers of `summary --csv`; the
# same store gives the same bytes but for the generated line; a store being written says so on
# its page; bad input (a missing or non-motornet file, an unknown campaign, an unwritable or
# non-directory --out) exits 2 with a message and leaves --out as it was. The screenshots go
# to build/report-shots/ for a person to look at. Under ASan the campaigns are W = 8 (the
# pages are the same code). Run from the repository root.
set -u
check_name=check_report
. tests/lib.sh
R=$(pwd)
SHOTS=$R/build/report-shots${MOTORNET_ASAN:+-asan}
mkdir -p "$SHOTS"
D=$T/r.db
# quick: lib.sh's quick_store, at W = 8 under ASan
if [ -n "${MOTORNET_ASAN:-}" ]; then
    sed "s/^W: 16/W: 8/" jobs/quick.yaml >"$T/quick.yaml"
    "$M" run "$T/quick.yaml" --db "$D" --threads 2 --quiet >"$T/run_quick.log" 2>&1 || [ $? = 3 ]
else
    quick_store "$D" >"$T/run_quick.log" 2>&1
fi || bad "run quick: $(cat "$T/run_quick.log")"
cat >"$T/spans.yaml" <<YAML
name: spans
W: 8
kappa: 1e-3
rho_M: 0.1
f0: [0, 0.01, 0.03]
motor_span: [segment, strand]
realizations: {min: 2, max: 4, target: 0.05, of: G_G0, batch: 2}
measure: [linear, nonaffine]
YAML
"$M" run "$T/spans.yaml" --db "$D" --threads 2 --quiet >"$T/run_spans.log" 2>&1 ||
    [ $? = 3 ] || bad "run spans: $(cat "$T/run_spans.log")"
"$M" run "$T/spans.yaml" --db "$D" --threads 2 --quiet >/dev/null 2>&1   # one more round
"$M" report --db "$D" --out "$T/rep" --quiet 2>"$T/rep.err" && [ -f "$T/rep/index.html" ] &&
    ok "report of quick and spans into rep/" || bad "report: $(cat "$T/rep.err")"

# in the browser
if [ -d tests/browser/node_modules/playwright-core ] && [ -x /usr/bin/chromium ]; then
    rm -f "$SHOTS"/*.png "$SHOTS"/*.json
    if node tests/browser/check_pages.mjs "$SHOTS" "$T/rep/index.html" "$T/rep/quick.html" \
        "$T/rep/spans.html" >"$T/browser.log" 2>&1; then
        ok "chromium: 3 pages, no console error, every image and link resolves ($SHOTS)"
    else
        bad "chromium: $(cat "$T/browser.log")"
    fi
    # the point table as the browser shows it against summary --csv (4 significant digits)
    "$M" summary --db "$D" --csv >"$T/sum.csv"
    /usr/bin/python3 - "$SHOTS" "$T/sum.csv" >"$T/cmp.log" 2>&1 <<'PY'
import csv, json, sys
shots, summary = sys.argv[1:]
rows = list(csv.DictReader(open(summary)))
bad = 0
for camp in ("quick", "spans"):
    tables = json.load(open("%s/%s.tables.json" % (shots, camp)))
    table = next(t for t in tables if t and t[0][0] == "point")
    head, body = table[0], table[1:]
    mine = [r for r in rows if r["campaign"] == camp]
    assert len(body) == len(mine), (camp, len(body), len(mine))
    for cells in body:
        page = dict(zip(head, cells))
        key = lambda r: (float(r["f0"]), r.get("motor_span", "segment"))
        match = [r for r in mine if key(r) == key(page)]
        assert len(match) == 1, (camp, page)
        r = match[0]
        for col in ("n", "n_unstable", "G", "G_G0", "G_se", "G_G0_se"):
            want = "-" if r[col] == "" else ("%.4g" if "se" not in col else "%.2g") % float(r[col])
            if col in ("n", "n_unstable"):
                want = r[col]
            if page[col] != want:
                print("%s point %s: %s = %s on the page, %s in summary --csv"
                      % (camp, page["point"], col, page[col], want))
                bad += 1
print("compared", sum(1 for r in rows if r["campaign"] in ("quick", "spans")), "points")
sys.exit(1 if bad else 0)
PY
    [ $? = 0 ] && ok "the pages' point tables equal summary --csv ($(tail -n 1 "$T/cmp.log"))" ||
        bad "point tables: $(cat "$T/cmp.log")"
else
    bad "no headless browser: make deps installs chromium and tests/browser's playwright-core"
fi

# the same bytes again, but for the generated line
"$M" report --db "$D" --out "$T/rep2" --quiet 2>/dev/null
for f in index.html quick.html spans.html; do
    grep -v '^<p class="note">Generated' "$T/rep/$f" >"$T/a"
    grep -v '^<p class="note">Generated' "$T/rep2/$f" >"$T/b"
    cmp -s "$T/a" "$T/b" || bad "report twice: $f differs"
done
diff -r -x '*.html' "$T/rep" "$T/rep2" >/dev/null && ok "report twice: the same bytes" ||
    bad "report twice: $(diff -r -q -x '*.html' "$T/rep" "$T/rep2" | head -3)"

# a store being written: the index says so
cp "$D" "$T/live.db"
q "$T/live.db" "UPDATE realizations SET status = 'running' WHERE id = (SELECT max(id) FROM realizations)"
"$M" report --db "$T/live.db" quick --out "$T/live" --quiet 2>/dev/null &&
    grep -q "A runner was writing this store" "$T/live/index.html" &&
    ok "a store with a running realization: the page says it was being written" ||
    bad "live store: no notice"

# bad input: exit 2, a message, --out untouched
mkdir "$T/keep"; echo mine >"$T/keep/x"
expect2() {
    what=$1; shift
    "$M" report "$@" --quiet >"$T/o" 2>"$T/e"; rc=$?
    if [ $rc = 2 ] && grep -q "$msg" "$T/e" && [ "$(cat "$T/keep/x")" = mine ] &&
        [ ! -e "$T/keep/index.html" ]; then ok "$what: exit 2, '$(head -c 90 "$T/e")'"
    else bad "$what: rc $rc, $(cat "$T/e")"; fi
}
msg="no such file"; expect2 "missing store" --db "$T/none.db" --out "$T/keep"
echo "not sqlite" >"$T/text.db"
msg="not a"; expect2 "non-SQLite file" --db "$T/text.db" --out "$T/keep"
sqlite3 "$T/other.db" "CREATE TABLE t (x)"
msg="not a motornet store"; expect2 "SQLite file of another program" --db "$T/other.db" --out "$T/keep"
msg="did you mean 'quick'"; expect2 "unknown campaign" --db "$D" quik --out "$T/keep"
msg="not a directory"; expect2 "--out is a file" --db "$D" --out "$T/keep/x"
if [ "$(id -u)" != 0 ]; then
    mkdir "$T/ro"; chmod 555 "$T/ro"
    msg="cannot write"; expect2 "unwritable --out" --db "$D" --out "$T/ro/rep"
fi
[ $fails -eq 0 ] || exit 1
