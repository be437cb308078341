"""report.py - `motornet report --db FILE [CAMPAIGN ...] --out DIR`: a store as static pages.

  python3 -m motornet.report --db FILE [CAMPAIGN ...] --out DIR [--draw-max-W N] [--quiet]

(`motornet report` runs this with the package on the path and MOTORNET set to itself.)
DIR/index.html lists every campaign (or those named) with its job file, version, counts and
CPU time; DIR/CAMPAIGN.html has the axes, the point table, plots of each measured quantity
against each varying axis (motornet.plot, the code of tools/plot_campaign.py), a picture of
one stored realization a point (`motornet draw --db`, up to W = --draw-max-W), the failures
with the command that reruns each, and the settings. The pages open from the file system: no
script, no network. The same store gives the same bytes but for the one "generated" line.
The pages are written into a new directory that replaces DIR only when all is written, so a
failure leaves DIR as it was. Exit status 2 on bad input, 1 when drawing or plotting fails.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

from . import report_data as rd
from . import report_html as rh

DRAW_MAX_W = 24  # drawing relaxes a network, and a W = 32 picture is a 0.8 MB SVG: none above
MAX_PICTURES = 12  # a campaign stays under ~2 MB: 12 thumbnails (45 kB) and their SVGs
THUMB_PX = 320  # thumbnails: 2 x the 13em they are shown at, sharp on a high-density screen


def _args(argv):
    ap = argparse.ArgumentParser(prog="motornet report", description=__doc__.split("\n")[0])
    ap.add_argument("--db", required=True, help="the store")
    ap.add_argument("--out", required=True, help="the directory of the pages")
    ap.add_argument("campaigns", nargs="*", help="campaigns to report (default: all)")
    ap.add_argument("--draw-max-W", type=int, default=DRAW_MAX_W,
                    help="draw points up to this W (default %d; 0: no pictures)" % DRAW_MAX_W)
    ap.add_argument("--max-pictures", type=int, default=MAX_PICTURES,
                    help="pictures a campaign at most (default %d)" % MAX_PICTURES)
    ap.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return ap.parse_args(argv)


def _fail(status, msg):
    """The command's error line (the prefix every motornet command prints) and its status."""
    print("motornet report: " + msg, file=sys.stderr)
    return status


class Progress:
    def __init__(self, quiet):
        self.quiet, self.t0 = quiet, time.time()

    def say(self, msg):
        if not self.quiet:
            print("motornet report: %5.1f s  %s" % (time.time() - self.t0, msg), file=sys.stderr)


def _slug(name):
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name)


def _plots(c, outdir, slug):
    """One SVG per measured quantity and numeric varying axis: [(file, alt)]. SVG only: it
    scales with the page, and half the bytes of a PNG beside it."""
    from . import plot
    from . import params
    # the plot module reads point_summary's columns (rho_m), the tables show job names (rho_M)
    rows = [{params.column(k): v for k, v in p.items() if k not in dict(rd.PARAMS).values()
             or k == params.column(k)} for p in c["points"] if p["n"] > 0]
    axes = [a for a in c["vary"] if a in rd.NUMERIC_AXES]
    made = []
    for q, _label in rd.QUANTITIES:
        if not any(p.get(q) is not None for p in rows):
            continue
        for x in axes:
            by = plot.series_params(rows, x)
            fig = plot.quantity_figure(rows, x=x, y=q, by=by, title=c["name"])
            stem = "%s/%s_vs_%s" % (slug, q, x)
            plot.figure_save(fig, os.path.join(outdir, stem), formats=("svg",))
            made.append((stem + ".svg", "%s against %s" % (q, x)))
    return made


def _pictures(c, db, outdir, slug, motornet, max_w, max_pictures, progress):
    """{point_id: (svg, png)}: the first done realization of each point up to W = max_w, of
    at most max_pictures points."""
    pics = {}
    drawn = [p for p in c["points"] if p["W"] <= max_w and p["point_id"] in c["first_done"]]
    if len(drawn) > max_pictures:  # evenly over the sorted points, the first and last among them
        drawn = [drawn[round(k * (len(drawn) - 1) / (max_pictures - 1))] for k in range(max_pictures)]
    field = "nonaffine" in c["measure"]
    for i, p in enumerate(drawn):
        rid = c["first_done"][p["point_id"]]
        svg = "%s/p%d.svg" % (slug, p["point_id"])
        cmd = [motornet, "draw", "--db", db, "--realization", str(rid),
               "--out", os.path.join(outdir, svg)] + (["--field"] if field else [])
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError("%s: %s" % (" ".join(cmd), out.stderr.strip()))
        pics[p["point_id"]] = (svg, _thumbnail(outdir, svg))
        if (i + 1) % 10 == 0:
            progress.say("%s: %d of %d pictures" % (c["name"], i + 1, len(drawn)))
    return pics


def _thumbnail(outdir, svg):
    """A small PNG of svg (draw's own PNG is full size: replaced), or the SVG itself where
    rsvg-convert is missing."""
    png = svg[:-4] + ".png"
    full = os.path.join(outdir, png)
    if os.path.exists(full):
        os.remove(full)
    try:
        subprocess.run(["rsvg-convert", "-b", "white", "-w", str(THUMB_PX), "-o", full,
                        os.path.join(outdir, svg)], check=True, capture_output=True)
    except (OSError, subprocess.CalledProcessError):
        return svg
    return png


def write(db, names, outdir, motornet, max_w, max_pictures, progress):
    """Writes the pages into outdir (an empty directory)."""
    con = rd.open_store(db)
    names = rd.campaign_names(con, names)
    states = rd.adaptive_states(motornet, db)
    live = con.execute("SELECT count(*) FROM realizations WHERE status = 'running'").fetchone()[0]
    generated = "Generated %s by motornet report from %s." % (
        time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), os.path.basename(db))
    campaigns = []
    for name in names:
        c = rd.campaign(con, name, db, states)
        slug = _slug(name)
        c["page"] = slug + ".html"
        os.makedirs(os.path.join(outdir, slug))
        progress.say("%s: %d points" % (name, len(c["points"])))
        plots = _plots(c, outdir, slug)
        pics = _pictures(c, db, outdir, slug, motornet, max_w, max_pictures, progress)
        with open(os.path.join(outdir, c["page"]), "w") as f:
            f.write(rh.campaign_page(c, db, plots, pics, generated))
        campaigns.append(c)
    with open(os.path.join(outdir, "index.html"), "w") as f:
        f.write(rh.index(db, os.path.basename(db), campaigns, generated, live))
    con.close()


def _replace(tmp, outdir):
    """Puts the finished tmp in the place of outdir."""
    if os.path.exists(outdir):
        old = tmp + ".old"
        os.rename(outdir, old)
        os.rename(tmp, outdir)
        shutil.rmtree(old)
    else:
        os.rename(tmp, outdir)


def main(argv=None):
    a = _args(argv)
    motornet = os.environ.get("MOTORNET") or shutil.which("motornet")
    progress = Progress(a.quiet)
    parent = os.path.dirname(os.path.abspath(a.out)) or "."
    if not motornet:
        return _fail(2, "run it as `motornet report` (or set MOTORNET to the motornet program)")
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        return _fail(2, "--out %s: not a directory" % a.out)
    if not os.path.isdir(parent) or not os.access(parent, os.W_OK):
        return _fail(2, "--out %s: cannot write in %s" % (a.out, parent))
    tmp = tempfile.mkdtemp(prefix=".report-", dir=parent)
    try:
        write(a.db, a.campaigns, tmp, motornet, a.draw_max_W, a.max_pictures, progress)
        os.chmod(tmp, 0o755)
        _replace(tmp, a.out)
    except rd.Bad as e:
        return _fail(2, str(e))
    except (RuntimeError, OSError) as e:
        return _fail(1, "%s (nothing written)" % e)
    finally:
        if os.path.exists(tmp):
            shutil.rmtree(tmp)
    progress.say("wrote %s" % os.path.join(a.out, "index.html"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
