#!/bin/sh
# check_docs.sh - every command of README.md and docs/*.md runs as printed, with $MOTORNET. The
# fenced blocks are split out by tests/doc_blocks.awk: ```sh blocks run with sh -e, each file's
# ```python blocks in one $PYTHON session (their output checked against the ```text block that
# follows each) and its ```sql blocks in one sqlite3 -bail session, all in a
# scratch directory that looks like the repository (build/motornet and `motornet` on PATH are
# the binary under test, jobs/ a copy, tools/ a link) and holds results.db, the store of the
# quick campaign (jobs/quick.yaml, lib.sh's quick_store; under MOTORNET_ASAN=1 with 2
# realizations a point, not 8).
# A block whose fence says ```sh norun (make check itself, SLURM, hour-long runs, packages that
# are not installed) is listed, not run; ```text is output; any other fence fails the check.
# The SQL of docs/REPRODUCTION*.md needs the figure campaigns' store: tests/check_figures.sh
# runs it.
set -u
check_name=check_docs
. tests/lib.sh
R=$(pwd)
PY=${PYTHON:-/usr/bin/python3}
W=$T/work
mkdir -p "$W/build" "$W/bin" "$T/blocks"
ln -s "$M" "$W/build/motornet"
ln -s "$M" "$W/bin/motornet"
ln -s "$R/tools" "$W/tools"
cp -R "$R/jobs" "$W/jobs"
if [ "${MOTORNET_ASAN:-0}" = 1 ]; then
    sed -i 's/^realizations: 8$/realizations: 2/' "$W/jobs/quick.yaml"
    grep -q '^realizations: 2$' "$W/jobs/quick.yaml" || bad "could not shrink jobs/quick.yaml for ASan"
    (cd "$W" && ./build/motornet run jobs/quick.yaml --db results.db --quiet)
else
    quick_store "$W/results.db"
fi >"$T/quick.log" 2>&1 && ok "the quick campaign into results.db" || { bad "quick campaign"; cat "$T/quick.log"; }

awk -v out="$T/blocks" -f tests/doc_blocks.awk README.md docs/*.md
if [ -s "$T/blocks/errors" ]; then bad "unmarked fences:"; cat "$T/blocks/errors"; fi
where() { # BLOCKFILE -> FILE.md:LINE
    b=$(basename "$1"); b=${b#*_}; b=${b%%.sh*}; b=${b%%.sql*}; b=${b%%.python*}
    f=${b%_*}; echo "$(echo "$f" | sed 's/^docs_/docs\//'):${b##*_}"
}
nrun=0
for b in "$T"/blocks/[0-9]*; do
    [ -e "$b" ] || continue
    w=$(where "$b")
    case $b in
    *.norun) echo "norun $w: $(head -1 "$b")" ;;
    *.sh)
        nrun=$((nrun + 1))
        if (cd "$W" && PATH="$W/bin:$PATH" sh -e "$b") >"$b.log" 2>&1; then ok "$w (sh, $(wc -l <"$b") lines)"
        else bad "$w: the block fails:"; cat "$b"; echo "-- its output:"; tail -n 20 "$b.log"; fi ;;
    esac
done
# SQL: one session per file (a block may use a TEMP view of an earlier one), a marker per block
for f in README.md docs/*.md; do
    case $f in docs/REPRODUCTION*.md) continue ;; esac
    n=$(echo "$f" | tr / _)
    set -- "$T"/blocks/[0-9]*_"${n}"_[0-9]*.sql
    [ -e "$1" ] || continue
    for b in "$@"; do echo ".print -- block $(where "$b")"; cat "$b"; done >"$T/$n.sql"
    nrun=$((nrun + $#))
    if (cd "$W" && sqlite3 -bail results.db <"$T/$n.sql") >"$T/$n.out" 2>&1; then
        ok "$f: $# SQL blocks on the quick store"
    else
        bad "$f: SQL fails in $(grep '^-- block' "$T/$n.out" | tail -1 | sed 's/^-- block //'):"
        tail -n 5 "$T/$n.out"
    fi
done
# Python: one session per file, its blocks in order (a block uses the names of the earlier ones,
# as in a notebook), with the package of this tree (src/python, build/libmotornet.so); the output
# of a block must be the ```text block right after it, where there is one.
for f in README.md docs/*.md; do
    n=$(echo "$f" | tr / _)
    set -- "$T"/blocks/[0-9]*_"${n}"_[0-9]*.python
    [ -e "$1" ] || continue
    for b in "$@"; do echo "print('-- block $(where "$b")', flush=True)"; cat "$b"; done >"$T/$n.py"
    nrun=$((nrun + $#))
    if (cd "$W" && PYTHONPATH="$R/src/python" "$PY" "$T/$n.py") >"$T/$n.pyout" 2>"$T/$n.pyerr"; then
        ok "$f: $# python blocks in one session"
    else
        bad "$f: python fails after $(grep '^-- block' "$T/$n.pyout" | tail -1 | sed 's/^-- block //'):"
        tail -n 20 "$T/$n.pyerr"
    fi
    for b in "$@"; do
        k=$(basename "$b" | cut -c1-3)
        set -- "$T"/blocks/"$(printf %03d "$(expr "$k" + 1)")"_"${n}"_[0-9]*.text
        [ -e "$1" ] || continue
        awk -v m="-- block $(where "$b")" '$0 == m { on = 1; next } /^-- block / { on = 0 } on' \
            "$T/$n.pyout" >"$b.out"
        if cmp -s "$b.out" "$1"; then ok "$(where "$b"): prints the output shown ($(wc -l <"$1") lines)"
        else bad "$(where "$b") prints other output than shown:"; diff "$1" "$b.out" | head -n 20; fi
    done
done
[ $nrun -ge 10 ] && ok "$nrun blocks run" || bad "only $nrun blocks found to run"
echo "$fails failed"
[ $fails -eq 0 ]
