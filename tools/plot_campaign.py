#!/usr/bin/python3
"""plot_campaign.py - one column of point_summary against another for any campaign of a
motornet store, one curve per value of --by, standard-error bars, as PNG and SVG.

  tools/plot_campaign.py --db FILE CAMPAIGN --x f0 --y G_G0 [--by kappa] [--where SQL]
      [--out fig.png] [--data]

Reads the store only through the point_summary view (docs/CAMPAIGNS.md), read-only, and never
runs anything. The error bars are the column Y_se where point_summary has one (NULL, as for
n = 1, draws no bar). An axis is logarithmic when all its plotted values are > 0 and span more
than a decade. --out gives the stem: fig.png writes fig.png and fig.svg (default:
CAMPAIGN_Y_vs_X.png). --data prints the plotted values as CSV (by, x, y, y_se; points without
a value of y are left out) instead of plotting, unless --out is given too. Every parameter
that varies within a curve must be x or in --by (--by kappa,rho_m), or be fixed by --where.
Exit status 2 on bad input (unknown campaign or column: the valid ones are listed).
"""
import argparse
import csv
import os
import sqlite3
import sys
import urllib.request

# The columns of point_summary that are parameters of a point (what a curve may vary in).
PARAMS = ["W", "Q", "kappa", "rho_m", "f0", "sigma_m", "motor", "n_sub", "settings"]
LABELS = {"G_G0": "G / G0", "sigma_m": "sigma_M = rho_M f0", "rho_m": "rho_M", "f0": "f0 (mu)",
          "kappa": "kappa (mu l0^2)", "G": "G (mu / l0)", "n_sub": "n_sub"}


class Bad(Exception):
    """Bad input: the message is printed and the exit status is 2."""


def fmt(v):
    return "%g" % v if isinstance(v, float) else str(v)


def open_store(path):
    if not os.path.exists(path):
        raise Bad("%s: no such file" % path)
    try:
        uri = "file:%s?mode=ro" % urllib.request.pathname2url(os.path.abspath(path))
        db = sqlite3.connect(uri, uri=True)
        cols = [r[1] for r in db.execute("PRAGMA table_info(point_summary)")]
    except sqlite3.DatabaseError as e:
        raise Bad("%s: not a motornet store (%s)" % (path, e))
    if not cols:
        raise Bad("%s: not a motornet store (it has no point_summary view)" % path)
    return db, cols


def check_column(db, cols, campaign, name, what, numeric):
    if name not in cols:
        raise Bad("--%s %s: point_summary has no such column; it has: %s"
                  % (what, name, ", ".join(cols)))
    if numeric:
        kinds = {r[0] for r in db.execute(
            'SELECT DISTINCT typeof("%s") FROM point_summary WHERE campaign = ?' % name,
            (campaign,))} - {"null"}
        if kinds - {"integer", "real"}:
            text = ("point_id", "campaign_id", "campaign", "hash", "motor", "settings")
            num = [c for c in cols if c not in text]
            raise Bad("--%s %s: a text column (use it as --by); the numeric ones are: %s"
                      % (what, name, ", ".join(num)))


def load(db, cols, a):
    """The plotted curves: [(by values, [(x, y, err), ...]), ...] and the constant parameters."""
    names = [r[0] for r in db.execute(
        "SELECT campaign, count(*) FROM point_summary GROUP BY campaign ORDER BY campaign")]
    if a.campaign not in names:
        raise Bad("campaign '%s' is not in %s; it holds: %s"
                  % (a.campaign, a.db, ", ".join(names) if names else "(no campaigns)"))
    by = [b for b in a.by.split(",") if b] if a.by else []
    check_column(db, cols, a.campaign, a.x, "x", True)
    check_column(db, cols, a.campaign, a.y, "y", True)
    for b in by:
        check_column(db, cols, a.campaign, b, "by", False)
    err = a.y + "_se" if a.y + "_se" in cols else None
    params = [p for p in PARAMS if p in cols]
    sel = ", ".join('"%s"' % c for c in [a.x, a.y, err or "NULL"] + by + params)
    sql = "SELECT %s FROM point_summary WHERE campaign = ?" % sel
    if a.where:
        sql += " AND (%s)" % a.where
    try:
        rows = db.execute(sql, (a.campaign,)).fetchall()
    except sqlite3.Error as e:
        raise Bad("--where %s: %s" % (a.where, e))
    if not rows:
        raise Bad("campaign '%s' has no points%s"
                  % (a.campaign, " with --where" if a.where else ""))
    kept = [r for r in rows if r[1] is not None and r[0] is not None]
    if not kept:
        raise Bad("campaign '%s' has no values of %s (not measured, or not run yet)"
                  % (a.campaign, a.y))
    if len(kept) < len(rows):
        print("plot_campaign.py: left out %d of %d points without a value of %s (n = 0, or not "
              "measured)" % (len(rows) - len(kept), len(rows), a.y), file=sys.stderr)
    nb = len(by)
    curves = {}
    for r in kept:
        curves.setdefault(tuple(r[3:3 + nb]), []).append(r)
    for key, rs in curves.items():
        at = {}
        for r in rs:
            at.setdefault(r[0], []).append(r)
        same_x = [g for g in at.values() if len(g) > 1]
        if same_x:
            # the parameters that differ between points at one x
            vary = [p for i, p in enumerate(params) if p not in by and p != a.x and
                    any(len({r[3 + nb + i] for r in g}) > 1 for g in same_x)]
            if "sigma_m" in vary and len(vary) > 1:
                vary.remove("sigma_m")  # = rho_m f0: follows the others
            label = ", ".join("%s = %s" % (b, fmt(v)) for b, v in zip(by, key)) or "the campaign"
            if not vary:
                raise Bad("%s has several points at one %s with the same parameters: twin points "
                          "of a job rerun with other settings (measure, relax, ...); keep one set "
                          "with --where (on point_id or hash)" % (label, a.x))
            one = len(vary) == 1
            raise Bad("%s has several points at one %s: %s %s too; add %s to --by or fix %s "
                      "with --where" % (label, a.x, ", ".join(vary), "varies" if one else "vary",
                                        "it" if one else "them", "it" if one else "them"))
    const = []
    for i, p in enumerate(params):
        vals = {r[3 + nb + i] for r in kept}
        if p not in (a.x, "settings") and p not in by and len(vals) == 1:
            const.append("%s = %s" % (p, fmt(vals.pop())))
    out = []
    for key in sorted(curves, key=lambda k: tuple((v is None, v) for v in k)):
        out.append((key, sorted(((r[0], r[1], r[2]) for r in curves[key]), key=lambda t: t[0])))
    return by, err, out, const


def is_log(values):
    v = [x for x in values if x is not None]
    return bool(v) and min(v) > 0 and max(v) > 10 * min(v)


def plot(a, by, err, curves, const, stem):
    try:
        import matplotlib
    except ImportError:
        raise Bad("no matplotlib for %s (make deps installs python3-matplotlib for "
                  "/usr/bin/python3); --data needs none" % sys.executable)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    xs = [p[0] for _, c in curves for p in c]
    ys = [p[1] for _, c in curves for p in c]
    xlog, ylog = is_log(xs), is_log(ys)
    for key, c in curves:
        label = ", ".join("%s = %s" % (b, fmt(v)) for b, v in zip(by, key)) or None
        e = [p[2] if p[2] is not None else 0.0 for p in c] if err else None
        ax.errorbar([p[0] for p in c], [p[1] for p in c], yerr=e, marker="o", ms=4,
                    capsize=3, lw=1.2, label=label)
    ax.set_xscale("log" if xlog else "linear")
    ax.set_yscale("log" if ylog else "linear")
    ax.set_xlabel(LABELS.get(a.x, a.x))
    ax.set_ylabel(LABELS.get(a.y, a.y) + (" (mean +- standard error)" if err else ""))
    ax.set_title("%s%s" % (a.campaign, (": " + ", ".join(const)) if const else ""), fontsize=9)
    if by:
        ax.legend(fontsize=8)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(stem + "." + ext, dpi=150 if ext == "png" else None)
    plt.close(fig)
    npts = sum(len(c) for _, c in curves)
    print("plot_campaign.py: wrote %s.png, %s.svg: %d curve%s, %d points; x %s %s, y %s %s"
          % (stem, stem, len(curves), "" if len(curves) == 1 else "s", npts, a.x,
             "log" if xlog else "linear", a.y, "log" if ylog else "linear"), file=sys.stderr)


def write_data(by, err, curves, a):
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(by + [a.x, a.y, err or a.y + "_se"])
    for key, c in curves:
        for x, y, e in c:
            w.writerow([fmt_exact(v) for v in list(key) + [x, y, e]])


def fmt_exact(v):
    if v is None:
        return ""
    return repr(v) if isinstance(v, float) else str(v)


def main(argv):
    ap = argparse.ArgumentParser(
        prog="plot_campaign.py", description=__doc__.split("\n\n")[0],
        epilog="Example: tools/plot_campaign.py --db results.db quick --x f0 --y G_G0")
    ap.add_argument("campaign", metavar="CAMPAIGN", help="the campaign's name")
    ap.add_argument("--db", required=True, help="the motornet store (SQLite)")
    ap.add_argument("--x", required=True, help="a numeric column of point_summary, e.g. f0")
    ap.add_argument("--y", required=True, help="a numeric column of point_summary, e.g. G_G0")
    ap.add_argument("--by", help="column(s), comma-separated: one curve per value, e.g. kappa")
    ap.add_argument("--where", help="an SQL condition on point_summary, e.g. \"motor = 'dipole'\"")
    ap.add_argument("--out", help="PNG path; the SVG goes beside it (default CAMPAIGN_Y_vs_X.png)")
    ap.add_argument("--data", action="store_true",
                    help="print the plotted values as CSV (and plot only if --out is given)")
    a = ap.parse_args(argv)
    try:
        db, cols = open_store(a.db)
        by, err, curves, const = load(db, cols, a)
    except Bad as e:
        print("plot_campaign.py: %s" % e, file=sys.stderr)
        return 2
    if a.data:
        write_data(by, err, curves, a)
    if a.out or not a.data:
        out = a.out or "%s_%s_vs_%s.png" % (a.campaign, a.y, a.x)
        stem = os.path.splitext(out)[0] if out.endswith((".png", ".svg")) else out
        try:
            plot(a, by, err, curves, const, stem)
        except Bad as e:
            print("plot_campaign.py: %s" % e, file=sys.stderr)
            return 2
        except OSError as e:
            print("plot_campaign.py: %s: %s" % (out, e), file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
