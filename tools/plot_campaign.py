#!/usr/bin/python3
"""plot_campaign.py - one column of point_summary against another for any campaign of a
motornet store, one series per value of --by, standard-error bars, as PNG and SVG.

  tools/plot_campaign.py --db FILE CAMPAIGN --x f0 --y G_G0 [--by kappa,rho_M] [--where SQL]
      [--out fig.png] [--data]

Parameters are named as the job file writes them or as the store's columns (rho_M or rho_m,
sigma_M or sigma_m). Reads the store only through the point_summary view, read-only, and
never runs anything. The error bars are the column Y_se where point_summary has one (NULL,
as for n = 1, draws no bar). An axis is logarithmic when all its plotted values are > 0 and
span more than a decade. Up to 8 series get a legend beside the axes; more get a colormap
with a colorbar for the --by parameter with the most values (log-scaled when its values span
more than a decade) and line styles (up to 4) or panels for the others: src/python/motornet/
plot.py, the module that draws it, says how. --out gives the stem: fig.png writes fig.png and
fig.svg (default: CAMPAIGN_Y_vs_X.png). --data prints the plotted values as CSV (by, x, y,
y_se; points without a value of y are left out) instead of plotting, unless --out is given
too. Every parameter that varies between the points at one x of a series (motor_span
included) must be x or in --by, or be fixed by --where: otherwise the tool names the ones
that vary. Exit status 2 on bad input (unknown campaign or column: the valid ones are listed).
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "src", "python"))
from motornet import plot  # noqa: E402  (the path above)


def write_data(c):
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(c.by + [c.x, c.y, c.y + "_se"])
    for key, pts in c.series:
        for x, y, e in pts:
            w.writerow([fmt_exact(v) for v in list(key) + [x, y, e]])


def fmt_exact(v):
    if v is None:
        return ""
    return repr(v) if isinstance(v, float) else str(v)


def describe(fig, c):
    """What the picture shows, for the closing message."""
    p = fig.motornet_layout
    n = p["n_series"]
    parts = ["%d curve%s, %d points" % (n, "" if n == 1 else "s", sum(len(s) for _, s in c.series))]
    if p["colour_key"] == "colorbar":
        parts.append("colour %s (colorbar%s)" % (p["colour"], ", log" if p["colour_log"] else ""))
    elif p["colour_key"] == "legend" and not p["series_legend"]:
        parts.append("colour %s (legend)" % p["colour"])
    elif p["series_legend"]:
        parts.append("legend of %d" % n)
    if p["style"] and not p["series_legend"]:
        parts.append("line style %s" % ",".join(p["style"]))
    if p["facets"]:
        parts.append("panels by %s" % ",".join(p["facets"]))
    parts.append("x %s %s, y %s %s" % (c.x, "log" if p["xlog"] else "linear", c.y,
                                       "log" if p["ylog"] else "linear"))
    return "; ".join(parts)


def main(argv):
    ap = argparse.ArgumentParser(
        prog="plot_campaign.py", description=__doc__.split("\n\n")[0],
        epilog="Example: tools/plot_campaign.py --db results.db quick --x f0 --y G_G0")
    ap.add_argument("campaign", metavar="CAMPAIGN", help="the campaign's name")
    ap.add_argument("--db", required=True, help="the motornet store (SQLite)")
    ap.add_argument("--x", required=True, help="a numeric column of point_summary, e.g. f0")
    ap.add_argument("--y", required=True, help="a numeric column of point_summary, e.g. G_G0")
    ap.add_argument("--by", help="parameters, comma-separated: one series per value, e.g. "
                    "kappa,rho_M")
    ap.add_argument("--where", help="an SQL condition on point_summary, e.g. "
                    "\"motor_span = 'strand'\"")
    ap.add_argument("--out", help="PNG path; the SVG goes beside it (default CAMPAIGN_Y_vs_X.png)")
    ap.add_argument("--data", action="store_true",
                    help="print the plotted values as CSV (and plot only if --out is given)")
    a = ap.parse_args(argv)
    by = [b for b in a.by.split(",") if b] if a.by else []
    try:
        rows, _ = plot.campaign_rows(a.db, a.campaign, a.where)
        c = plot.curves(rows, a.x, a.y, by)
    except plot.PlotError as e:
        print("plot_campaign.py: %s" % e, file=sys.stderr)
        return 2
    if c.left_out:
        print("plot_campaign.py: left out %d of %d points without a value of %s (n = 0, or not "
              "measured)" % (c.left_out, len(rows), a.y), file=sys.stderr)
    if a.data:
        write_data(c)
    if a.out or not a.data:
        out = a.out or "%s_%s_vs_%s.png" % (a.campaign, a.y, a.x)
        stem = os.path.splitext(out)[0] if out.endswith((".png", ".svg")) else out
        try:
            fig = plot.quantity_figure(c, a.x, a.y, title=a.campaign)
            plot.figure_save(fig, stem)
        except ImportError:
            print("plot_campaign.py: no matplotlib for %s (make deps installs "
                  "python3-matplotlib for /usr/bin/python3); --data needs none" % sys.executable,
                  file=sys.stderr)
            return 2
        except OSError as e:
            print("plot_campaign.py: %s: %s" % (out, e), file=sys.stderr)
            return 1
        print("plot_campaign.py: wrote %s.png, %s.svg: %s" % (stem, stem, describe(fig, c)),
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
