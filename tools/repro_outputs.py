#!/usr/bin/python3
"""repro_outputs.py - rewrite the printed output of the W = 64 queries of docs/REPRODUCTION_QUERIES.md.

Every ```sql block that reads a *_paper campaign is run read-only on the shipped store
(docs/data/figures.db) with `sqlite3 -header -column`, exactly as a reader would run it, and
the ```text block right after it is replaced by what sqlite3 prints (inserted if missing).
tests/check_figures.sh checks that the two agree, so run this after shipping a new store and
before writing the verdicts:

  /usr/bin/python3 tools/repro_outputs.py [--doc docs/REPRODUCTION_QUERIES.md] [--db docs/data/figures.db]
"""
import argparse
import re
import subprocess
import sys

FENCE = re.compile(r"^```(\w*)")


def blocks(lines):
    """(start, end, lang) of every fenced block: lines[start] opens it, lines[end] closes it."""
    out, k = [], 0
    while k < len(lines):
        m = FENCE.match(lines[k])
        if m:
            j = k + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append((k, j, m.group(1)))
            k = j
        k += 1
    return out


def run(db, sql):
    p = subprocess.run(["sqlite3", "-readonly", "-header", "-column", db], input=sql,
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("repro_outputs: the query fails:\n%s\n%s" % (sql, p.stderr))
    return [l.rstrip() for l in p.stdout.rstrip("\n").split("\n")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--doc", default="docs/REPRODUCTION_QUERIES.md")
    ap.add_argument("--db", default="docs/data/figures.db")
    a = ap.parse_args()
    lines = open(a.doc).read().split("\n")
    n = 0
    # from the end, so that earlier line numbers stay valid while blocks change length
    bl = blocks(lines)
    for i in range(len(bl) - 1, -1, -1):
        s, e, lang = bl[i]
        sql = "\n".join(lines[s + 1:e])
        if lang != "sql" or "_paper'" not in sql:
            continue
        out = ["```text"] + run(a.db, sql + "\n") + ["```"]
        nxt = bl[i + 1] if i + 1 < len(bl) else None
        if nxt and nxt[2] == "text" and all(l.strip() == "" for l in lines[e + 1:nxt[0]]):
            lines[nxt[0]:nxt[1] + 1] = out
        else:
            lines[e + 1:e + 1] = [""] + out
        n += 1
    open(a.doc, "w").write("\n".join(lines))
    print("repro_outputs: %d outputs of %s from %s" % (n, a.doc, a.db))


if __name__ == "__main__":
    main()
