"""report_html.py - the HTML of `motornet report` (report_data.py gives the data).

Static pages with one inline style sheet: no script, no font or file from elsewhere, so a
page opens from the file system with no network. Every value is escaped.
"""
import html
import json

from . import report_data as rd

STYLE = """
body { font: 15px/1.45 sans-serif; margin: 1.5em auto; max-width: 78em; padding: 0 1em;
       color: #1a1a1a; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 1.8em;
       border-bottom: 1px solid #ccc; }
div.scroll { overflow-x: auto; }
table { border-collapse: collapse; margin: .6em 0; font-size: 13px; }
th, td { border: 1px solid #d4d4d4; padding: 2px 7px; text-align: right; }
th { background: #f0f0f0; position: sticky; top: 0; }
td.t, th.t { text-align: left; }
tr:nth-child(even) td { background: #fafafa; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; font-size: 12px; }
.note { color: #555; } .warn { background: #fff3cd; padding: .4em .7em; }
.plots img { width: 37em; max-width: 100%; margin: .3em; border: 1px solid #eee; }
.pics figure { display: inline-block; margin: .3em; width: 13em; vertical-align: top;
       font-size: 12px; }
.pics img { width: 13em; height: 13em; object-fit: contain; border: 1px solid #ddd; }
code { font-size: 12px; }
"""


def cpu(seconds):
    """CPU time as a person reads it: seconds below a minute, then h:mm:ss."""
    if seconds < 60:
        return "%.1f CPU s" % seconds
    s = int(round(seconds))
    return "%d:%02d:%02d CPU (h:mm:ss)" % (s // 3600, s // 60 % 60, s % 60)


def esc(x):
    return html.escape("" if x is None else str(x), quote=True)


def num(x, digits=4):
    """A value as the tables show it: 4 significant digits, '-' where there is none."""
    if x is None or x == "":
        return "-"
    if isinstance(x, float):
        return "%.*g" % (digits, x)
    return str(x)


def page(title, body, generated):
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>%s</title>\n<style>%s</style>\n</head>\n<body>\n%s\n"
            "<p class=\"note\">%s</p>\n</body>\n</html>\n"
            % (esc(title), STYLE, body, esc(generated)))


def table(head, rows, left=()):
    """An HTML table; the columns named in left are left-aligned text."""
    out = ["<table>", "<tr>" + "".join(
        "<th%s>%s</th>" % (' class="t"' if h in left else "", esc(h)) for h in head) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(
            "<td%s>%s</td>" % (' class="t"' if h in left else "", c) for h, c in zip(head, r))
            + "</tr>")
    out.append("</table>")
    return '<div class="scroll">' + "\n".join(out) + "</div>"


def index(db, store_title, campaigns, generated, live):
    rows = []
    for c in campaigns:
        k = c["counts"]
        states = ", ".join("%d %s" % (n, s) for s, n in sorted(c["states"].items())) or "-"
        rows.append(['<a href="%s">%s</a>' % (esc(c["page"]), esc(c["name"])),
                     str(len(c["points"])), str(k["total"]), str(k["done"]), str(k["failed"]),
                     str(k["unstable"]), str(k["pending"] + k["running"]), esc(states),
                     esc(cpu(k["cpu_s"])), esc(c["created"]), esc(c["code_version"])])
    body = ["<h1>motornet report: %s</h1>" % esc(store_title)]
    if live:
        body.append('<p class="warn">A runner was writing this store when the report was made: '
                    '%d realizations were running or pending. The page shows what was done '
                    'then; run <code>motornet report</code> again when it ends.</p>' % live)
    body.append("<p>%d campaigns in <code>%s</code>. Each name links to its page: the axes, "
                "the point table, plots of every measured quantity against every axis that "
                "varies, pictures of stored realizations, the failures with the command that "
                "reruns each, and the settings.</p>" % (len(campaigns), esc(db)))
    body.append(table(["campaign", "points", "realizations", "done", "failed", "unstable",
                       "to run", "adaptive states", "CPU", "created", "version"], rows,
                      left=("campaign", "adaptive states", "CPU", "created", "version")))
    for c in campaigns:
        body.append('<h2 id="%s">%s</h2>' % (esc(c["name"]), esc(c["name"])))
        body.append("<pre>%s</pre>" % esc(c["yaml"]))
    return page("motornet report: " + store_title, "\n".join(body), generated)


def _point_rows(c):
    head = ["point"] + [n for n, _ in rd.PARAMS] + ["n", "n_unstable", "failed", "to run",
                                                    "state", "rel. s.e."]
    shown = [q for q, _ in rd.QUANTITIES if any(p.get(q) is not None for p in c["points"])]
    for q in shown:
        head += [q, q + "_se"]
    if "settings" in c["vary"]:
        head.append("settings")
    rows = []
    for p in c["points"]:
        r = ['<a href="#p%d">%d</a>' % (p["point_id"], p["point_id"])]
        r += [esc(num(p[n], 6)) for n, _ in rd.PARAMS]
        r += [str(p["n"]), str(p["n_unstable"]), str(p["failed"]), str(p["to_run"]),
              esc(p["state"] or "-"), esc(num(_float(p["rel_se"]), 3))]
        for q in shown:
            r += [esc(num(p.get(q))), esc(num(p.get(q + "_se"), 2))]
        if "settings" in c["vary"]:
            r.append("<code>%s</code>" % esc(p["settings"]))
        rows.append(r)
    return head, rows


def _float(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def campaign_page(c, db, plots, pictures, generated):
    k = c["counts"]
    body = ['<p><a href="index.html">all campaigns</a></p>',
            "<h1>%s</h1>" % esc(c["name"]),
            "<p>%d points, %d realizations: %d done, %d failed, %d unstable to shear, %d to "
            "run; %s. Created %s by %s.</p>"
            % (len(c["points"]), k["total"], k["done"], k["failed"], k["unstable"],
               k["pending"] + k["running"], esc(cpu(k["cpu_s"])), esc(c["created"]),
               esc(c["code_version"]))]
    body.append("<p>Varying: %s. Fixed: %s.</p>" % (
        esc(", ".join(c["vary"]) or "nothing"),
        esc(", ".join("%s = %s" % (n, num(v, 6)) for n, v in c["fixed"].items()))))
    if c["rule"]:
        r = c["rule"]
        body.append("<p>Sampling: %s.</p>" % esc(
            "adaptive, %d..%d realizations a point in batches of %d%s" % (
                r["min"], r["max"], r["batch"],
                ", until the relative s.e. of %s is <= %g" % (r["quantity"], r["target"])
                if r["target"] is not None else ", until %d are done" % r["min"])
            if r["adaptive"] else "%d realizations a point" % r["min"]))
    body.append(_stiffening(c))
    body.append("<h2>Points</h2><p class=\"note\">Means over the done realizations that are "
                "stable to shear, with standard errors (_se); sorted by the parameters. "
                "<code>motornet summary --db %s --csv</code> prints the same numbers.</p>"
                % esc(db))
    head, rows = _point_rows(c)
    body.append(table(head, rows, left=("motor", "motor_span", "state", "settings")))
    body.append("<h2>Plots</h2>")
    if plots:
        body.append('<div class="plots">' + "\n".join(
            '<a href="%s"><img src="%s" alt="%s"></a>' % (esc(f), esc(f), esc(alt))
            for f, alt in plots) + "</div>")
    else:
        body.append("<p>No axis varies with a measured value to plot.</p>")
    body.append(_pictures(c, db, pictures))
    body.append(_failures(c))
    body.append(_provenance(c))
    return page("motornet report: " + c["name"], "\n".join(body), generated)


def _stiffening(c):
    axis, rows = rd.stiffening(c)
    if not rows:
        return ""
    out = ["<h2>Where G/G0 rises</h2>", '<p class="note">Per series: the first %s whose mean '
           "G/G0 is more than two standard errors above 1, the largest mean G/G0, and how "
           "noisy the means are (relative standard error of G/G0 over the points with motors)."
           "</p>" % esc(axis)]
    body = []
    for r in rows:
        rise = r["rise"]
        top = r["top"]
        body.append([esc(r["series"] or "all points"),
                     esc("%s = %s (G/G0 = %s +- %s)" % (axis, num(rise[axis]), num(rise["G_G0"]),
                                                        num(rise["G_G0_se"], 2))
                         if rise else "does not rise"),
                     esc("%s +- %s at %s = %s" % (num(top["G_G0"]), num(top["G_G0_se"], 2),
                                                  axis, num(top[axis]))),
                     esc("%s .. %s (median %s)" % (num(r["rse"][0], 2), num(r["rse"][-1], 2),
                                                   num(r["rse"][len(r["rse"]) // 2], 2))
                         if r["rse"] else "-")])
    out.append(table(["series", "rises at", "largest G/G0", "rel. s.e."], body,
                     left=("series", "rises at", "largest G/G0", "rel. s.e.")))
    return "\n".join(out)


def _pictures(c, db, pictures):
    out = ["<h2>Pictures</h2>", '<p class="note">One stored realization a point, rebuilt and '
           "relaxed from the store with its own parameters and seed: filaments, crosslinks "
           "(black), motors (red)%s. A thumbnail links to its SVG.</p>"
           % (", and the non-affine displacement of a small shear (arrows)"
              if "nonaffine" in c["measure"] else "")]
    figs, undrawn = [], []
    for p in c["points"]:
        label = ", ".join("%s=%s" % (n, num(p[n], 4)) for n in c["vary"] if n != "settings")
        pic = pictures.get(p["point_id"])
        rid = c["first_done"].get(p["point_id"])
        if pic:
            figs.append('<figure id="p%d"><a href="%s"><img src="%s" alt="point %d"></a>'
                        "<figcaption>point %d: %s (realization %d)</figcaption></figure>"
                        % (p["point_id"], esc(pic[0]), esc(pic[1]), p["point_id"],
                           p["point_id"], esc(label), rid))
        else:
            undrawn.append('<span id="p%d">%d</span>' % (p["point_id"], p["point_id"]))
    if undrawn:
        out.append("<p>Not drawn (no done realization, W above --draw-max-W, or beyond "
                   "--max-pictures): points %s. <code>motornet draw --db %s --point ID --idx 0 "
                   "--field --out p.svg</code> draws one.</p>" % (", ".join(undrawn), esc(db)))
    if figs:
        out.append('<div class="pics">' + "\n".join(figs) + "</div>")
    return "\n".join(out)


def _failures(c):
    out = ["<h2>Failures</h2>"]
    if not c["failures"]:
        out.append("<p>No realization failed.</p>")
        return "\n".join(out)
    rows = [[str(f["id"]), '<a href="#p%d">%d</a>' % (f["point_id"], f["point_id"]),
             str(f["idx"]), str(f["seed"]), str(f["attempts"]), esc(f["error"]),
             "<code>%s</code>" % esc(f["rerun"])] for f in c["failures"]]
    out.append(table(["realization", "point", "idx", "seed", "attempts", "reason",
                      "rerun it"], rows, left=("reason", "rerun it")))
    return "\n".join(out)


def _provenance(c):
    out = ["<h2>Settings</h2><p class=\"note\">The measurements and the relaxer of the points "
           "(their settings are part of a point's identity).</p>"]
    for s in c["settings"]:
        n = sum(1 for p in c["points"] if p["settings"] == s)
        out.append("<p>%d point%s: <code>%s</code></p>"
                   % (n, "" if n == 1 else "s", esc(_pretty(s))))
    for g in c["twins"]:
        out.append('<p class="warn">Twin points (the same parameters, other settings): %s</p>'
                   % esc("; ".join("point %d: %s" % (p["point_id"], p["settings"]) for p in g)))
    out.append("<h3>Submissions</h3>")
    out.append(table(["submitted", "version", "new points", "new realizations"],
                     [[esc(s["submitted"]), esc(s["code_version"]), str(s["new_points"]),
                       str(s["new_realizations"])] for s in c["submissions"]],
                     left=("submitted", "version")))
    return "\n".join(out)


def _pretty(s):
    try:
        return json.dumps(json.loads(s), sort_keys=True)
    except ValueError:
        return s
