"""motornet.plot - a measured quantity against a parameter, one series per value of other
parameters, readable at any grid size: what tools/plot_campaign.py and the store's report draw.

Reading a store (the point_summary view only, read-only, standard library only):

    rows, columns = campaign_rows("results.db", "quick", where=None)
        the campaign's point_summary rows as dicts (columns: the view's column names);
        PlotError if the file is not a store, the campaign is not in it (the message lists
        those it holds) or the --where condition is not valid SQL.

Series (no matplotlib needed):

    c = curves(rows, x, y, by=())
        the points with a value of y, grouped into series by the parameters in `by` and
        sorted by x: c.series = [(key, [(x, y, y_se), ...]), ...] with key the tuple of the
        `by` values; c.by, c.x, c.y the job file's names (motornet.params: rho_M, not
        rho_m); c.consts the parameters with a single value, as "W = 8"; c.left_out the
        rows without y. y_se is the column y + "_se" (None where there is none or it is
        NULL). Every parameter that varies between points at one x of a series must be x or
        in `by`: otherwise PlotError names the parameters that vary (motor_span included), or
        says that the points are twins of a job rerun with other settings.

    series_params(rows, x)
        the parameters (job names) for `by` that make every series a function of x: those
        that vary, less the one of sigma_M = rho_M f0 that the others fix.

Figures (matplotlib, imported only here):

    fig = quantity_figure(rows, x, y, by=(), title=None, xlog=None, ylog=None)
        a matplotlib Figure. rows is a list of dicts or a pandas DataFrame of
        point_summary-like rows (columns x, y, optionally y + "_se", the parameters in by),
        or the Curves of curves() (then x, y and by are taken from it);
        x, y and by name columns either way (rho_M or rho_m). fig.motornet_layout says what
        was chosen (a dict: n_series, colour, colour_key, colour_log, style, facets, xlog,
        ylog).
    figure_save(fig, stem)           stem.png (150 dpi) and stem.svg, the same bytes for the
                                     same rows
    figure_geometry(fig)             where things landed, for tests: axes_fraction (the
                                     data axes' share of the figure), colorbars, legends
                                     (entries each), legends_over_axes, inside (all that
                                     is drawn lies within the image: no label is cut)

How the series are drawn (the thresholds are module constants):

* up to LEGEND_MAX (8) series: one legend entry per series, colour by the `by` parameter
  with the most values and line style by the others; the legend sits to the right of the
  axes (the figure widens for it), never over the data.
* more series: the numeric `by` parameter with the most values takes a sequential colormap
  (viridis) with a colorbar, log-scaled when its values are > 0 and span more than a decade;
  with at most LEGEND_MAX values and other parameters beside it, a colour legend instead.
  The remaining parameters, in the order given, become line styles while their combinations
  number at most STYLE_MAX (4); the rest become small multiples, one panel per combination,
  at most FACET_COLUMNS (3) panels a row (2 for 4 panels), with shared axes. The line
  styles are listed under the colours of a colour legend; beside a colorbar, in rows above
  the axes (with panels: right of the top-right one, the colorbar under the panels).
* An axis is logarithmic when all its values are > 0 and span more than a decade (xlog and
  ylog override). Labels use the job file's names with units; the title lists the campaign
  and the parameters that are constant, wrapped to the figure's width. The layout engine
  (constrained layout) keeps every label, legend and colorbar inside the image.
"""
import math
import numbers
import os
import sqlite3
import textwrap
import urllib.request

from . import params

LEGEND_MAX = 8  # series (or colour values) that get a legend entry each
STYLE_MAX = 4  # combinations of the other parameters drawn as line styles, not panels
FACET_COLUMNS = 3  # panels a row
STYLES = [("-", "o"), ("--", "s"), (":", "^"), ("-.", "D")]  # line style and marker
TEXT_COLUMNS = ("campaign", "hash", "motor", "motor_span", "settings")
IDS = ("point_id", "campaign_id")  # numbers, but not quantities to plot


class PlotError(ValueError):
    """Bad input for a plot: the message says what and what is valid."""


# ---------------------------------------------------------------- the store

def campaign_rows(path, campaign, where=None):
    """The point_summary rows of a campaign as dicts, and the view's columns."""
    if not os.path.exists(path):
        raise PlotError("%s: no such file" % path)
    try:
        uri = "file:%s?mode=ro" % urllib.request.pathname2url(os.path.abspath(path))
        db = sqlite3.connect(uri, uri=True)
        cols = [r[1] for r in db.execute("PRAGMA table_info(point_summary)")]
    except sqlite3.DatabaseError as e:
        raise PlotError("%s: not a motornet store (%s)" % (path, e))
    if not cols:
        raise PlotError("%s: not a motornet store (it has no point_summary view)" % path)
    try:
        names = [r[0] for r in db.execute(
            "SELECT DISTINCT campaign FROM point_summary ORDER BY campaign")]
        if campaign not in names:
            raise PlotError("campaign '%s' is not in %s; it holds: %s" % (
                campaign, path, ", ".join(names) if names else "(no campaigns)"))
        sql = "SELECT * FROM point_summary WHERE campaign = ?"
        if where:
            sql += " AND (%s)" % where
        try:
            cur = db.execute(sql + " ORDER BY point_id", (campaign,))
        except sqlite3.Error as e:
            raise PlotError("--where %s: %s" % (where, e))
        keys = [d[0] for d in cur.description]
        rows = [dict(zip(keys, r)) for r in cur]
    finally:
        db.close()
    if not rows:
        raise PlotError("campaign '%s' has no points%s"
                        % (campaign, " with --where" if where else ""))
    return rows, cols


# ---------------------------------------------------------------- series

def fmt(v):
    """A parameter's value as a label shows it: %g for floats."""
    return "%g" % v if isinstance(v, float) else str(v)


def _missing(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def _numeric(v):
    return isinstance(v, numbers.Real) and not isinstance(v, bool)  # numpy's too


def _records(rows):
    """rows as a list of dicts, NaN (a DataFrame's NULL) as None."""
    if hasattr(rows, "to_dict"):
        rows = rows.to_dict("records")
    return [{k: (None if _missing(v) else v) for k, v in r.items()} for r in rows]


class Curves:
    """The series of a plot (see the module's docstring)."""

    def __init__(self, x, y, by, series, consts, left_out, has_se):
        self.x, self.y, self.by = x, y, by
        self.series, self.consts, self.left_out, self.has_se = series, consts, left_out, has_se


def column_check(rows, columns, name, what, numeric):
    """The store's column for a user's name (either spelling), or PlotError listing the
    valid ones (the numeric ones if numeric)."""
    col = params.column(name)
    if col not in columns:
        raise PlotError("--%s %s: point_summary has no such column; it has: %s"
                        % (what, name, ", ".join(params.job_name(c) for c in columns)))
    if numeric and any(not _numeric(r.get(col)) for r in rows if r.get(col) is not None):
        num = [params.job_name(c) for c in columns if c not in TEXT_COLUMNS + IDS]
        raise PlotError("--%s %s: a text column (use it as --by); the numeric ones are: %s"
                        % (what, name, ", ".join(num)))
    return col


def _vary_message(label, x, vary):
    if not vary:
        return ("%s has several points at one %s with the same parameters: twin points of a "
                "job rerun with other settings (measure, relax, ...); keep one set with --where "
                "(on settings, point_id or hash)" % (label, x))
    one = len(vary) == 1
    return ("%s has several points at one %s: %s %s too; add %s to --by or fix %s with --where"
            % (label, x, ", ".join(vary), "varies" if one else "vary", "it" if one else "them",
               "it" if one else "them"))


def varying(group, x, by):
    """The parameters (job names) other than x and by that differ between the rows of one
    x of a series; sigma_M (= rho_M f0) only if nothing else does."""
    vary = [params.job_name(p) for p in params.COLUMNS
            if p != x and p not in by and len({r.get(p) for r in group}) > 1]
    if "sigma_M" in vary and len(vary) > 1:
        vary.remove("sigma_M")
    return vary


def series_params(rows, x):
    """The parameters (job names) for `by` that make every series of the rows a function of
    x: those that vary, less the one of sigma_M = rho_M f0 that the others fix (sigma_M, or
    f0 when x is sigma_M). A `by` for a plot of everything the rows hold (the report's)."""
    rows = _records(rows)
    xc = params.column(x)
    drop = {xc, "f0" if xc == "sigma_m" else "sigma_m"}
    return [params.job_name(p) for p in params.COLUMNS
            if p not in drop and rows and p in rows[0] and len({r.get(p) for r in rows}) > 1]


def curves(rows, x, y, by=()):
    """The series of y against x by the parameters in by (see the module's docstring)."""
    rows = _records(rows)
    columns = list(rows[0]) if rows else []
    if isinstance(by, str):
        by = [b for b in by.split(",") if b]
    xc = column_check(rows, columns, x, "x", True)
    yc = column_check(rows, columns, y, "y", True)
    bys = []
    for b in by:
        c = column_check(rows, columns, b, "by", False)
        if c not in bys:
            bys.append(c)
    se = yc + "_se" if yc + "_se" in columns else None
    kept = [r for r in rows if r.get(xc) is not None and r.get(yc) is not None]
    if not kept:
        names = {r.get("campaign") for r in rows} - {None}
        raise PlotError("%s no values of %s (not measured, or not run yet)" % (
            "campaign '%s' has" % names.pop() if len(names) == 1 else "the rows have", y))
    groups = {}
    for r in kept:
        groups.setdefault(tuple(r.get(b) for b in bys), []).append(r)
    by_names = [params.job_name(b) for b in bys]
    series = []
    for key in sorted(groups, key=lambda k: tuple((v is None, v) for v in k)):
        at = {}
        for r in groups[key]:
            at.setdefault(r[xc], []).append(r)
        for g in at.values():
            if len(g) > 1:
                label = series_label(by_names, key) or "the campaign"
                raise PlotError(_vary_message(label, params.job_name(xc), varying(g, xc, bys)))
        pts = sorted((r[xc], r[yc], r.get(se) if se else None) for r in groups[key])
        series.append((key, pts))
    consts = []
    for p in params.COLUMNS:
        vals = {r.get(p) for r in kept}
        if p in columns and p != xc and p not in bys and len(vals) == 1:
            consts.append("%s = %s" % (params.job_name(p), fmt(vals.pop())))
    has_se = any(e is not None for _, pts in series for _, _, e in pts)
    return Curves(params.job_name(xc), y if yc == y else params.job_name(yc), by_names, series,
                  consts, len(rows) - len(kept), has_se)


def series_label(names, key):
    return ", ".join("%s = %s" % (n, fmt(v)) for n, v in zip(names, key))


def is_log(values):
    """A log axis: all values > 0 and spanning more than a decade."""
    v = [x for x in values if x is not None]
    return bool(v) and all(_numeric(x) for x in v) and min(v) > 0 and max(v) > 10 * min(v)


# ---------------------------------------------------------------- the layout

def _values(c, i):
    return sorted({k[i] for k, _ in c.series}, key=lambda v: (v is None, v))


def plan(c):
    """What each `by` parameter becomes: a dict with n_series, colour (a by index or None),
    colour_key ('legend', 'colorbar' or None), colour_log, style and facets (lists of by
    indices). The thresholds are in the module's docstring."""
    n = len(c.series)
    nvals = [len(_values(c, i)) for i in range(len(c.by))]
    p = {"n_series": n, "colour": None, "colour_key": None, "colour_log": False,
         "style": [], "facets": [], "series_legend": False}
    if not c.by:
        return p
    numeric = [i for i in range(len(c.by)) if all(_numeric(v) for v in _values(c, i))]
    pool = numeric if n > LEGEND_MAX and numeric else range(len(c.by))
    colour = max(pool, key=lambda i: (nvals[i], -i))
    rest = [i for i in range(len(c.by)) if i != colour]
    p["colour"] = colour
    if n <= LEGEND_MAX:
        p.update(colour_key="legend", style=rest, series_legend=True)
        return p
    for i in rest:  # line styles while their combinations are few, then panels
        combos = len({tuple(k[j] for j in p["style"] + [i]) for k, _ in c.series})
        p["style" if combos <= STYLE_MAX and not p["facets"] else "facets"].append(i)
    if nvals[colour] > LEGEND_MAX or not rest:
        p["colour_key"] = "colorbar"
        p["colour_log"] = colour in numeric and is_log(_values(c, colour))
    else:
        p["colour_key"] = "legend"
    return p


def _colours(c, p):
    """A colour per value of the colour parameter, and the colorbar's mappable (or None)."""
    import matplotlib
    import matplotlib.colors as mcolors
    vals = _values(c, p["colour"]) if p["colour"] is not None else [None]
    if p["colour_key"] != "colorbar":
        cyc = matplotlib.colormaps["tab10"]
        return {v: cyc(i % 10) for i, v in enumerate(vals)}, None
    numeric = all(_numeric(v) for v in vals)
    pos = vals if numeric else list(range(len(vals)))
    lo, hi = min(pos), max(pos)
    if hi == lo:
        hi = lo + 1
    norm = (mcolors.LogNorm(lo, hi) if p["colour_log"] else mcolors.Normalize(lo, hi))
    cmap = matplotlib.colormaps["viridis"]
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    sm.set_array([])
    sm.motornet_ticks = None if numeric else (pos, [fmt(v) for v in vals])
    return {v: cmap(norm(q)) for v, q in zip(vals, pos)}, sm


def _subset_key(key, idx):
    return tuple(key[i] for i in idx)


def _title(c, title, width_in):
    text = "%s%s" % (title or "", (": " if title and c.consts else "") + ", ".join(c.consts))
    chars = max(30, int(width_in * 72 / (9 * 0.55)))
    return "\n".join(textwrap.wrap(text, chars)) if text else None


def _layout_axes(c, p):
    """The figure and its panels: {facet key: axes}. A Figure of its own (Agg), not
    pyplot's: the caller's backend and pyplot's state are left alone."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    if not p["facets"]:
        fig = Figure(figsize=(6.4, 4.6), layout="constrained")
        FigureCanvasAgg(fig)
        return fig, {(): fig.subplots()}
    keys = sorted({_subset_key(k, p["facets"]) for k, _ in c.series},
                  key=lambda k: tuple((v is None, v) for v in k))
    n = len(keys)
    ncol = n if n <= FACET_COLUMNS else min(FACET_COLUMNS, math.ceil(math.sqrt(n)))
    nrow = (len(keys) + ncol - 1) // ncol
    fig = Figure(figsize=(3.3 * ncol + 1.2, 3.0 * nrow + 1.0), layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(nrow, ncol, sharex=True, sharey=True, squeeze=False)
    flat = [a for row in axs for a in row]
    for a in flat[len(keys):]:
        a.set_visible(False)
    names = [c.by[i] for i in p["facets"]]
    for i, (k, a) in enumerate(zip(keys, flat)):
        a.set_title("\n".join(textwrap.wrap(series_label(names, k), 44)), fontsize=8)
        if i + ncol >= len(keys):  # nothing under it: the x axis is labelled here
            a.xaxis.set_tick_params(labelbottom=True)
            a.set_xlabel(params.label(c.x))
    return fig, dict(zip(keys, flat))


def _draw_series(c, p, panels, colours):
    import matplotlib.colors
    many = p["n_series"] > LEGEND_MAX
    styles = {}
    for key, pts in c.series:
        ax = panels[_subset_key(key, p["facets"])]
        skey = _subset_key(key, p["style"])
        ls, mk = STYLES[styles.setdefault(skey, len(styles)) % len(STYLES)]
        col = colours[key[p["colour"]]] if p["colour"] is not None else "C0"
        err = [e if e is not None else 0.0 for _, _, e in pts] if c.has_se else None
        label = series_label(c.by, key) if p["series_legend"] else None
        # many series: thin, faint bars, so that the lines stay legible
        ecol = matplotlib.colors.to_rgba(col, 0.4 if many else 1.0)
        ax.errorbar([q[0] for q in pts], [q[1] for q in pts], yerr=err, color=col, ls=ls,
                    marker=mk, ms=2.5 if many else 4, lw=1.0 if many else 1.2, ecolor=ecol,
                    capsize=0 if many else 3, elinewidth=0.7, label=label)
    return styles


def _style_handles(c, p, styles):
    import matplotlib.lines as mlines
    names = [c.by[i] for i in p["style"]]
    return [mlines.Line2D([], [], color="0.2", ls=STYLES[i % len(STYLES)][0],
                          marker=STYLES[i % len(STYLES)][1], label=series_label(names, k))
            for k, i in sorted(styles.items(), key=lambda t: t[1])]


def _keys(fig, c, p, panels, colours, styles, sm):
    """The colorbar and the legends, outside the data: one legend right of the axes (the
    series, or the colour's values with the line styles below them), or a colorbar with the
    line styles in a row above the axes. Returns the legend right of the axes, if any. One
    legend an axes: the layout engine makes room for that one only."""
    import matplotlib.lines as mlines
    if p["colour"] is None:  # one series: no key
        return None
    axes = list(panels.values())
    spec = [a.get_subplotspec() for a in axes]
    corner = max(zip(spec, axes), key=lambda t: (-t[0].rowspan.start, t[0].colspan.start))[1]
    right = dict(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)
    if p["series_legend"]:
        return corner.legend(**right)
    if p["colour_key"] == "legend":
        h = [mlines.Line2D([], [], color=col, marker="o", ls="-", label=fmt(v))
             for v, col in colours.items()]
        if p["style"]:  # a second section, under its own heading
            h += [mlines.Line2D([], [], ls="none", label=", ".join(c.by[i] for i in p["style"]))]
            h += _style_handles(c, p, styles)
        return corner.legend(handles=h, title=c.by[p["colour"]], title_fontsize=8, **right)
    # with panels: the colorbar under them, the line styles right of the top-right panel;
    # one axes: the colorbar right of it, the line styles in rows above it (two keys on one
    # side leave a gap in the layout)
    wide = bool(p["facets"])
    cb = fig.colorbar(sm, ax=axes, location="bottom" if wide else "right",
                      shrink=0.6 if wide else 1.0, pad=0.02, aspect=40 if wide else 20)
    cb.set_label(params.label(c.by[p["colour"]]))
    cb.ax.tick_params(labelsize=8)
    if sm.motornet_ticks:
        cb.set_ticks(sm.motornet_ticks[0], labels=sm.motornet_ticks[1])
    fig.motornet_colorbars = [cb.ax]
    if not p["style"]:
        return None
    h = _style_handles(c, p, styles)
    if p["facets"]:
        return corner.legend(handles=h, **right)
    _legend_above(fig, axes[0], h)
    return None


def _legend_above(fig, ax, handles):
    """A legend in rows above the axes, as many entries a row as fit its width."""
    above = dict(loc="lower left", bbox_to_anchor=(0.0, 1.02), borderaxespad=0.0, fontsize=8)
    lg = ax.legend(handles=handles, ncol=len(handles), **above)
    fig.canvas.draw()
    w, aw = lg.get_window_extent().width, ax.get_window_extent().width
    if w > aw:
        ax.legend(handles=handles, ncol=max(1, int(len(handles) * aw / w)), **above)


def _widen_for(fig, legend):
    """Widens the figure by the width of the legend right of the axes, so that the axes keep
    theirs."""
    if legend is None:
        return
    fig.canvas.draw()
    w = legend.get_window_extent().width / fig.dpi
    fig.set_size_inches(fig.get_figwidth() + w + 0.1, fig.get_figheight())


def quantity_figure(rows, x, y, by=(), title=None, xlog=None, ylog=None):
    """y against x, one series per value of the parameters in by (see the module's
    docstring), as a matplotlib Figure."""
    c = rows if isinstance(rows, Curves) else curves(rows, x, y, by)
    p = plan(c)
    fig, panels = _layout_axes(c, p)
    fig.motornet_colorbars = []
    colours, sm = _colours(c, p)
    styles = _draw_series(c, p, panels, colours)
    xs = [q[0] for _, pts in c.series for q in pts]
    ys = [q[1] for _, pts in c.series for q in pts]
    xl = is_log(xs) if xlog is None else xlog
    yl = is_log(ys) if ylog is None else ylog
    ylab = params.label(c.y) + (" (mean +- standard error)" if c.has_se else "")
    for a in panels.values():
        a.set_xscale("log" if xl else "linear")
        a.set_yscale("log" if yl else "linear")
        a.grid(True, which="major", alpha=0.3)
        a.tick_params(labelsize=8)
    if p["facets"]:
        fig.supylabel(ylab, fontsize=10)
    else:
        panels[()].set_xlabel(params.label(c.x))
        panels[()].set_ylabel(ylab)
    _widen_for(fig, _keys(fig, c, p, panels, colours, styles, sm))
    t = _title(c, title, fig.get_figwidth())
    if t:
        fig.suptitle(t, fontsize=9)
    p["colour"] = c.by[p["colour"]] if p["colour"] is not None else None
    p["style"] = [c.by[i] for i in p["style"]]
    p["facets"] = [c.by[i] for i in p["facets"]]
    p.update(xlog=xl, ylog=yl)
    fig.motornet_layout = p
    return fig


def figure_save(fig, stem):
    """stem.png and stem.svg; the same rows give the same bytes (no date, fixed ids)."""
    import matplotlib
    with matplotlib.rc_context({"svg.hashsalt": "motornet"}):
        fig.savefig(stem + ".png", dpi=150, metadata={"Software": None})
        fig.savefig(stem + ".svg", metadata={"Date": None})


def figure_geometry(fig):
    """Where the figure's parts landed: axes_fraction, the data axes' share of the figure's
    area; colorbars; legends, the entries of each; legends_over_axes, the legends that
    overlap a data axes; inside, whether everything drawn lies within the image."""
    from matplotlib.legend import Legend
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    cbs = getattr(fig, "motornet_colorbars", [])
    data = [a for a in fig.axes if a.get_visible() and a not in cbs]
    area = sum(a.get_position().width * a.get_position().height for a in data)
    legends = [g for a in data for g in a.get_children() if isinstance(g, Legend)]
    boxes = [a.get_window_extent(r) for a in data]
    over = sum(1 for g in legends if any(g.get_window_extent(r).overlaps(b) for b in boxes))
    tb = fig.get_tightbbox(r)  # inches; a legend the layout ignores is not in it: test each
    inside = (tb.x0 >= -0.01 and tb.y0 >= -0.01 and tb.x1 <= fig.get_figwidth() + 0.01
              and tb.y1 <= fig.get_figheight() + 0.01)
    for g in legends:
        b = g.get_window_extent(r)
        inside = inside and b.x0 >= 0 and b.y0 >= 0 and b.x1 <= fig.bbox.width + 0.5 and \
            b.y1 <= fig.bbox.height + 0.5
    return {"axes_fraction": area, "colorbars": len(cbs),
            "legends": [len(g.get_texts()) for g in legends], "legends_over_axes": over,
            "inside": inside, "size_in": (fig.get_figwidth(), fig.get_figheight())}
