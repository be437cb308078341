#!/usr/bin/python3
"""plot_figures.py - the paper's Figs. 2-7 from a motornet SQLite store, as PNG and SVG.

Reads only the database (tables points/realizations/results/curves, views point_summary and
curve_summary; docs/STORE.md), never runs the simulation. Figure N reads the campaign(s)
of jobs/figN_*.yaml by name (--scale ci or --ci: the *_ci companions; --scale paper: the
*_paper jobs at W = 64). With --dump every plotted series
is also written as DIR/figN.json, so a test can compare a plotted value with a direct query.

  /usr/bin/python3 tools/plot_figures.py --db out/figures.db --out out/figures
      [--scale full|ci|paper] [--span segment|strand] [--dump]
      [--only 2,5] [--field PASSIVE.xyz ACTIVE.xyz]

Active sigma_c (docs/MODEL.md): along one series (campaign, motor, kappa, Q, rho_M, n_sub; points
ordered by sigma_M = rho_M f0), the first sigma_M at which the mean over realizations of G/G0
(G0 the motor-free twin of the same network) reaches c = 2, interpolated linearly in
log(G/G0) vs log(sigma_M) between the last point below and the first point at or above c. If
the first point is already above c, sigma_c is only bounded (<= that sigma_M) and is left out;
if no point reaches c, there is none.
"""
import argparse
import json
import math
import os
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

C_FACTOR = 2.0
MOTORS = ("dipole", "restlength")


def n_range(points):
    """The realizations per point of a figure: "8", or "1-8"."""
    ns = sorted({p["n"] for p in points})
    return "%d" % ns[0] if len(ns) == 1 else "%d-%d" % (ns[0], ns[-1])


def affine_curve(Q, gammas):
    """sigma_aff(gamma), K_aff(gamma) of docs/MODEL.md (mu = l0 = 1)."""
    C = 0.5 * (2 / math.sqrt(3)) * (1 - Q)
    sig, K = [], []
    for g in gammas:
        d1 = d2 = 0.0
        for k in range(3):
            th = k * math.pi / 3
            s, c = math.sin(th), math.cos(th)
            lam = math.sqrt(1 + 2 * g * s * c + g * g * s * s)
            l1 = (s * c + g * s * s) / lam
            l2 = (s * s - l1 * l1) / lam
            d1 += 2 * (lam - 1) * l1
            d2 += 2 * (l1 * l1 + (lam - 1) * l2)
        sig.append(C * d1)
        K.append(C * d2)
    return sig, K


def g_aff(Q):
    return math.sqrt(3) / 4 * (1 - Q)


def logspace(a, b, n):
    return [a * (b / a) ** (k / (n - 1)) for k in range(n)]


class Store:
    SUFFIX = {"full": "", "ci": "_ci", "paper": "_paper"}

    def __init__(self, path, scale, span="segment"):
        if not os.path.exists(path):
            sys.exit("plot_figures: no database '%s'" % path)
        self.db = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
        self.db.row_factory = sqlite3.Row
        self.suffix = self.SUFFIX[scale]
        self.span = span

    def name(self, base):
        # the motor campaigns of the strand span are their own (jobs/fig*_strand*.yaml); the
        # passive ramps (Figs. 2, 3) have one campaign for both
        strand = self.span == "strand" and not base.startswith(("fig2_", "fig3_"))
        return base + ("_strand" if strand else "") + self.suffix

    def has(self, base):
        return self.db.execute("SELECT 1 FROM campaigns WHERE name = ?",
                               (self.name(base),)).fetchone() is not None

    def points(self, base, where="1", args=()):
        q = ("SELECT * FROM point_summary WHERE campaign = ? AND n > 0 AND (%s) "
             "ORDER BY motor, n_sub, Q, kappa, rho_m, f0" % where)
        rows = [dict(r) for r in self.db.execute(q, (self.name(base),) + tuple(args))]
        # A job resubmitted with other settings (e.g. a new default ftol) adds new points with
        # the same parameters; plot one per parameter set: the most realizations, then newest.
        best = {}
        for r in rows:
            key = tuple(r[k] for k in ("W", "Q", "kappa", "rho_m", "f0", "motor", "n_sub"))
            b = best.get(key)
            if b is None or (r["n"], r["point_id"]) > (b["n"], b["point_id"]):
                best[key] = r
        return [r for r in rows if best[tuple(r[k] for k in ("W", "Q", "kappa", "rho_m", "f0",
                                                            "motor", "n_sub"))] is r]

    def curve(self, point_id):
        """Mean sigma and K per ramp step with the standard error of K over realizations."""
        q = """SELECT c.step, count(*) AS n, avg(c.sigma) AS sigma, avg(c.K) AS K,
                      avg(c.K * c.K) AS K2
               FROM curves c JOIN realizations r ON r.id = c.realization_id
               WHERE r.point_id = ? AND r.status = 'done' AND c.sigma > 0 AND c.K > 0
               GROUP BY c.step ORDER BY c.step"""
        out = []
        for r in self.db.execute(q, (point_id,)):
            n = r["n"]
            var = max(r["K2"] - r["K"] ** 2, 0.0) * n / (n - 1) if n > 1 else 0.0
            out.append((r["sigma"], r["K"], math.sqrt(var / n) if n > 1 else 0.0))
        return out


def series_by(points, keys):
    groups = {}
    for p in points:
        groups.setdefault(tuple(p[k] for k in keys), []).append(p)
    return groups


def active_sigma_c(pts, c=C_FACTOR):
    """pts: points of one series with rho_m > 0. Returns (sigma_c or None, note)."""
    pts = sorted((p for p in pts if p["sigma_m"] > 0 and p["G_G0"] is not None),
                 key=lambda p: p["sigma_m"])
    for k, p in enumerate(pts):
        if p["G_G0"] >= c:
            if k == 0:
                return None, "above c at the smallest sigma_M"
            a = pts[k - 1]
            x1, x2 = math.log(a["sigma_m"]), math.log(p["sigma_m"])
            y1, y2 = math.log(max(a["G_G0"], 1e-300)), math.log(p["G_G0"])
            t = (math.log(c) - y1) / (y2 - y1) if y2 != y1 else 0.0
            return math.exp(x1 + t * (x2 - x1)), "interpolated"
    return None, "never reaches c"


def slope_guides(ax, x0, y0, slopes=(1.0, 0.5), decades=1.0):
    for s, style in zip(slopes, ("k--", "k:")):
        xs = [x0, x0 * 10 ** decades]
        ax.plot(xs, [y0, y0 * 10 ** (s * decades)], style, lw=1,
                label="slope %s" % ("1" if s == 1 else "1/2"))


class Figures:
    def __init__(self, store, out, dump):
        self.s, self.out, self.dump = store, out, dump
        os.makedirs(out, exist_ok=True)
        self.written = []

    def save(self, fig, name, data):
        # the campaign the figure was read from, in small print (scale and motor span)
        fig.text(0.995, 0.003, "campaign " + data.get("campaign", "?"), ha="right", va="bottom",
                 fontsize=6, color="0.4")
        for ext in ("png", "svg"):
            path = os.path.join(self.out, "%s.%s" % (name, ext))
            fig.savefig(path, dpi=110)
            self.written.append(path)
        plt.close(fig)
        if self.dump:
            path = os.path.join(self.out, name + ".json")
            with open(path, "w") as f:
                json.dump(data, f, indent=1, sort_keys=True)
            self.written.append(path)

    @staticmethod
    def errorbar(ax, x, y, yerr, **kw):
        yerr = [e if e is not None else 0.0 for e in yerr]
        return ax.errorbar(x, y, yerr=yerr, capsize=2, ms=4, **kw)

    @staticmethod
    def plain_log_ticks(axis, values):
        """A log axis over less than two decades (Fig. 3's and 6's <L> = 3 .. 20): ticks at the
        data values, labelled plainly; matplotlib's minor labels (3x10^0, ...) overlap there."""
        vs = sorted(v for v in set(values) if v > 0)
        if vs and vs[-1] / vs[0] < 100:
            axis.set_major_locator(matplotlib.ticker.FixedLocator(vs))
            axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())

    @staticmethod
    def clear_inset(ax, frac=0.56):
        """Raise the top of a log y-axis so the data fill its lower frac: the inset at the
        upper left (axes y 0.6-0.93) and the legend at the upper right then cover no curve
        (they hid the stiff series and the low one)."""
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, lo * (hi / lo) ** (1 / frac))

    # Fig. 2 and 3: passive K(sigma) and the linear G inset
    def passive_ramps(self, name, base, key, label, inset_x, inset_label, affine_Q):
        s = self.s
        pts = s.points(base, "rho_m = 0")
        if not pts:
            print("plot_figures: %s: no data in campaign %s" % (name, s.name(base)))
            return
        fig, ax = plt.subplots(figsize=(6.4, 5.2))
        data = {"figure": name, "campaign": s.name(base), "series": [], "inset": []}
        kmin, smin = float("inf"), float("inf")
        for p in sorted(pts, key=lambda p: p[key]):
            cu = s.curve(p["point_id"])
            if not cu:
                continue
            xs, ys, es = zip(*cu)
            lab = label(p)
            self.errorbar(ax, xs, ys, es, fmt="o-", label=lab)
            kmin, smin = min(kmin, min(ys)), min(smin, min(xs))
            data["series"].append({"label": lab, "point_id": p["point_id"], key: p[key],
                                   "n": p["n"], "sigma": xs, "K": ys, "K_se": es})
        sa, Ka = affine_curve(affine_Q, logspace(1e-3, 1, 200))
        ax.plot(sa, Ka, "r--", lw=1.5, label="affine (Q = %g)" % affine_Q)
        if math.isfinite(smin):
            ax.plot([30 * smin, 3000 * smin], [kmin / 2, 50 * kmin], "k--", lw=1,
                    label="slope 1")
            ax.plot([1e-3, 1e-1], [2e-3, 2e-2], "k:", lw=1, label="slope 1/2")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\sigma_{\rm ext}$ ($\mu/\ell_0$)")
        ax.set_ylabel(r"$K = d\sigma/d\gamma$ ($\mu/\ell_0$)")
        ax.set_title("%s: W = %d, %s realizations per point" % (name, pts[0]["W"], n_range(pts)),
                     fontsize=9)
        ax.legend(fontsize=7, loc="lower right")
        ins = ax.inset_axes([0.1, 0.6, 0.33, 0.33])
        ps = sorted(pts, key=inset_x)
        xs = [inset_x(p) for p in ps]
        ys = [p["G"] for p in ps]
        es = [p["G_se"] for p in ps]
        self.errorbar(ins, xs, ys, es, fmt="ks-")
        ga = [g_aff(p["Q"]) for p in ps] if affine_Q != 0 else [g_aff(0)] * len(ps)
        ins.plot(xs, ga, "r--", lw=1)
        ins.set_xscale("log")
        ins.set_yscale("log")
        self.plain_log_ticks(ins.xaxis, xs)
        ins.set_xlabel(inset_label, fontsize=7)
        ins.set_ylabel("G", fontsize=7)
        ins.tick_params(labelsize=6)
        data["inset"] = [{"x": x, "G": y, "G_se": e, "G_aff": a, "point_id": p["point_id"]}
                         for x, y, e, a, p in zip(xs, ys, es, ga, ps)]
        self.save(fig, name, data)

    def fig2(self):
        self.passive_ramps("fig2", "fig2_passive_kappa", "kappa",
                           lambda p: r"$\kappa$ = %.3g" % p["kappa"], lambda p: p["kappa"],
                           r"$\kappa$", 0.25)

    def fig3(self):
        self.passive_ramps("fig3", "fig3_passive_length", "Q",
                           lambda p: r"$\langle L\rangle$ = %.3g" % (1 / p["Q"]),
                           lambda p: 1 / p["Q"], r"$\langle L\rangle = 1/Q$", 0)

    # Fig. 4-6: active networks, one panel per motor model
    def active(self, name, base, series_key, series_label, x_of, xlabel, y_of, ylabel,
               inset=None):
        s = self.s
        pts = s.points(base, "rho_m > 0")
        if not pts:
            print("plot_figures: %s: no data in campaign %s" % (name, s.name(base)))
            return
        models = [m for m in MOTORS if any(p["motor"] == m for p in pts)]
        fig, axes = plt.subplots(1, len(models), figsize=(6.0 * len(models), 5.0),
                                 squeeze=False)
        data = {"figure": name, "campaign": s.name(base), "series": [], "inset": []}
        for ax, model in zip(axes[0], models):
            mp = [p for p in pts if p["motor"] == model]
            groups = series_by(mp, (series_key, "n_sub"))
            for (sv, nsub), g in sorted(groups.items()):
                g = sorted(g, key=x_of)
                xs = [x_of(p) for p in g]
                ys = [y_of(p)[0] for p in g]
                es = [y_of(p)[1] for p in g]
                lab = series_label(g[0]) + ("" if nsub == 2 else ", n_sub = %d" % nsub)
                line = self.errorbar(ax, xs, ys, es, fmt="o-", label=lab)
                lone = [(x, y) for x, y, p in zip(xs, ys, g) if p["n"] < 2]
                if lone:  # one realization: no error bar to read, so no filled marker
                    ax.plot(*zip(*lone), "o", ms=6, mfc="white", mec=line[0].get_color(), zorder=5)
                data["series"].append({
                    "label": lab, "motor": model, series_key: sv, "n_sub": nsub,
                    "x": xs, "y": ys, "y_se": es, "point_ids": [p["point_id"] for p in g],
                    "folded_fraction": [self.folded(p["point_id"]) for p in g]})
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            if "G_0" in ylabel:
                ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
                ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_title("%s, %s motors: W = %d, %s realizations per point%s" %
                         (name, model, mp[0]["W"], n_range(mp),
                          " (open: 1)" if min(p["n"] for p in mp) < 2 else ""), fontsize=9)
            if inset:
                self.clear_inset(ax)
                inset(ax, model, mp, data)
            ax.legend(fontsize=7, loc="upper right" if inset else "lower right")
        fig.tight_layout()
        self.save(fig, name, data)

    def folded(self, point_id):
        r = self.s.db.execute(
            """SELECT avg(s.folded_fraction) FROM results s JOIN realizations r
               ON r.id = s.realization_id WHERE r.point_id = ? AND r.status = 'done'""",
            (point_id,)).fetchone()
        return r[0]

    def fig4(self):
        def inset(ax, model, mp, data):
            ins = ax.inset_axes([0.1, 0.6, 0.33, 0.33])
            for rho, g in sorted(series_by(mp, ("rho_m",)).items()):
                g = [p for p in sorted(g, key=lambda p: p["sigma_m"]) if p["n_sub"] == 2]
                xs = [p["sigma_m"] for p in g]
                ys = [p["G_G0"] for p in g]
                ins.plot(xs, ys, "o-", ms=3)
                data["inset"].append({"motor": model, "rho_m": rho[0], "sigma_m": xs,
                                      "G_G0": ys})
            ins.set_xscale("log")
            ins.set_yscale("log")
            ins.set_xlabel(r"$\sigma_M = \rho_M f_0$", fontsize=7)
            ins.set_ylabel(r"$G/G_0$", fontsize=7)
            ins.tick_params(labelsize=6)

        self.active("fig4", "fig4_motor_density", "rho_m",
                    lambda p: r"$\rho_M$ = %g (Q = %g, $\kappa$ = %g)" % (p["rho_m"], p["Q"],
                                                                         p["kappa"]),
                    lambda p: p["f0"], r"$f_0$ ($\mu$)", lambda p: (p["G_G0"], p["G_G0_se"]),
                    r"$G/G_0$", inset)

    def sigma_c_inset(self, ax, model, mp, data, key, x_of, xlabel, passive_base):
        ins = ax.inset_axes([0.1, 0.6, 0.33, 0.33])
        act = []
        for (sv,), g in sorted(series_by([p for p in mp if p["n_sub"] == 2], (key,)).items()):
            sc, note = active_sigma_c(g)
            act.append({"x": x_of(g[0]), key: sv, "sigma_c": sc, "note": note})
        xa = [a["x"] for a in act if a["sigma_c"]]
        ya = [a["sigma_c"] for a in act if a["sigma_c"]]
        ins.plot(xa, ya, "rs-", ms=4, label="active")
        pas = []
        if self.s.has(passive_base):
            for p in self.s.points(passive_base, "rho_m = 0 AND sigma_c IS NOT NULL"):
                if any(abs(p[key] - a[key]) <= 1e-9 * abs(a[key]) for a in act):
                    pas.append({"x": x_of(p), key: p[key], "sigma_c": p["sigma_c"],
                                "sigma_c_se": p["sigma_c_se"], "point_id": p["point_id"]})
        pas.sort(key=lambda a: a["x"])
        if pas:
            self.errorbar(ins, [a["x"] for a in pas], [a["sigma_c"] for a in pas],
                          [a["sigma_c_se"] for a in pas], fmt="ko-", label="passive")
        ins.set_xscale("log")
        ins.set_yscale("log")
        self.plain_log_ticks(ins.xaxis, [a["x"] for a in act + pas])
        ins.set_xlabel(xlabel, fontsize=7)
        ins.set_ylabel(r"$\sigma_c$", fontsize=7)
        ins.tick_params(labelsize=6)
        ins.legend(fontsize=6)
        data["inset"].append({"motor": model, "active": act, "passive": pas,
                              "passive_campaign": self.s.name(passive_base)})

    def fig5(self):
        def inset(ax, model, mp, data):
            self.sigma_c_inset(ax, model, mp, data, "kappa", lambda p: p["kappa"],
                               r"$\kappa$", "fig2_passive_kappa")
            xs = [p["sigma_m"] for p in mp]
            if xs:
                slope_guides(ax, min(xs) * 3, min(p["G"] for p in mp) * 3, slopes=(1.0,))

        self.active("fig5", "fig5_motor_kappa", "kappa",
                    lambda p: r"$\kappa$ = %g (Q = %g, $\rho_M$ = %g)" % (p["kappa"], p["Q"],
                                                                         p["rho_m"]),
                    lambda p: p["sigma_m"], r"$\sigma_M = \rho_M \ell_0 f_0$ ($\mu/\ell_0$)",
                    lambda p: (p["G"], p["G_se"]), r"$G$ ($\mu/\ell_0$)", inset)

    def fig6(self):
        def inset(ax, model, mp, data):
            self.sigma_c_inset(ax, model, mp, data, "Q", lambda p: 1 / p["Q"],
                               r"$\langle L\rangle$", "fig3_passive_length")
            xs = [p["sigma_m"] for p in mp]
            if xs:
                slope_guides(ax, min(xs) * 3, min(p["G"] for p in mp) * 3, slopes=(1.0,))

        self.active("fig6", "fig6_motor_length", "Q",
                    lambda p: r"$\langle L\rangle$ = %.3g ($\kappa$ = %g, $\rho_M$ = %g)" %
                    (1 / p["Q"], p["kappa"], p["rho_m"]),
                    lambda p: p["sigma_m"], r"$\sigma_M = \rho_M \ell_0 f_0$ ($\mu/\ell_0$)",
                    lambda p: (p["G"], p["G_se"]), r"$G$ ($\mu/\ell_0$)", inset)

    # Fig. 7: Gamma passive vs active from the store; the fields from `motornet draw --xyz`
    def fig7(self, fields):
        s = self.s
        pts = s.points("fig7_nonaffine")
        if not pts:
            print("plot_figures: fig7: no data in campaign %s" % s.name("fig7_nonaffine"))
            return
        ncol = 1 + (2 if fields else 0)
        fig, axes = plt.subplots(1, ncol, figsize=(5.0 * ncol, 4.8), squeeze=False)
        ax = axes[0][0]
        data = {"figure": "fig7", "campaign": s.name("fig7_nonaffine"), "bars": []}
        labels, vals, errs, cols = [], [], [], []
        for p in pts:
            if p["rho_m"] == 0 and p["motor"] != "dipole":
                continue  # the passive point of each motor model is the same network
            lab = ("passive" if p["rho_m"] == 0 else
                   "%s\n$\\rho_M$=%g, $f_0$=%g" % (p["motor"], p["rho_m"], p["f0"]))
            labels.append(lab)
            vals.append(p["Gamma"])
            errs.append(p["Gamma_se"] or 0.0)
            cols.append("0.4" if p["rho_m"] == 0 else "#d01010")
            data["bars"].append({"label": lab, "motor": p["motor"], "rho_m": p["rho_m"],
                                 "f0": p["f0"], "Gamma": p["Gamma"], "Gamma_se": p["Gamma_se"],
                                 "n": p["n"], "point_id": p["point_id"],
                                 "folded_fraction": self.folded(p["point_id"])})
        ax.bar(range(len(vals)), vals, yerr=errs, color=cols, capsize=3)
        ax.set_xticks(range(len(vals)))
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_yscale("log")
        ax.set_ylabel(r"$\Gamma = \langle |\delta r_{NA}|^2\rangle / \delta\gamma^2$")
        ax.set_title("fig7: non-affinity, W = %d, Q = %g, $\\kappa$ = %g" %
                     (pts[0]["W"], pts[0]["Q"], pts[0]["kappa"]), fontsize=9)
        if fields:
            fmax = None
            for k, path in enumerate(fields):
                xyz = read_xyz(path)
                mags = [math.hypot(u, v) for u, v in zip(xyz["u"], xyz["v"])]
                if fmax is None:
                    fmax = max(mags) if mags else 1.0  # the passive field sets the scale
                axf = axes[0][1 + k]
                greys = [str(0.8 * (1 - min(max(math.log10(m / fmax) + 1, 0), 1)))
                         if m > 0 else "0.8" for m in mags]
                axf.quiver(xyz["x"], xyz["y"], xyz["u"], xyz["v"], color=greys,
                           angles="xy", scale_units="xy", scale=fmax / 2.0, width=0.004)
                mx, my = xyz["motor_xy"]
                axf.plot(mx, my, "o", color="#d01010", ms=3, ls="none")
                axf.set_aspect("equal")
                axf.set_xlim(0, xyz["Lx"])
                axf.set_ylim(0, xyz["Ly"])
                axf.set_title("%s: %s, Gamma = %.3g" % ("ab"[k], os.path.basename(path),
                                                        xyz["Gamma"]), fontsize=8)
                data.setdefault("fields", []).append({"file": path, "max": max(mags),
                                                      "n": len(mags)})
        fig.tight_layout()
        self.save(fig, "fig7", data)


    # The finite-size figure: the headline points of jobs/finite_size_paper.yaml
    # at W = 32 and 96, with W = 64 from the same points of the Fig. 4 campaigns (the same
    # networks) and W = 128 from jobs/finite_size_128.yaml, per motor span, each series with
    # its fit G/G0 = G_inf + b/W (docs/REPRODUCTION_QUERIES.md, pW); the last panel is their
    # passive G0 per size.
    def finite_size(self):
        s = self.s
        if not s.has("fig4_motor_density") or s.suffix != "_paper":
            print("plot_figures: finite size: only at --scale paper (finite_size_paper)")
            return
        spans = ("segment", "strand")

        def w_axis(ax):  # W on a log axis, labelled at the four sizes
            ax.set_xscale("log")
            ax.set_xticks([32, 64, 96, 128])
            ax.set_xlim(28, 146)  # the same on every panel, whichever sizes it has
            ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xlabel("W")

        fig, axes = plt.subplots(1, 3, figsize=(15.0, 5.8), squeeze=False)
        data = {"figure": "finite_size",
                "campaign": "finite_size_paper + fig4 (W = 64) + finite_size_128",
                "series": [], "G0": []}
        q = """SELECT * FROM point_summary WHERE n > 0 AND motor = 'dipole' AND motor_span = ?
               AND rho_m IN (0.061, 0.12) AND f0 > 0.002 AND f0 < 0.011
               AND campaign IN ('finite_size_paper', 'finite_size_128', ?)
               ORDER BY rho_m, f0, W"""
        for ax, span in zip(axes[0], spans):
            base = "fig4_motor_density" + ("_strand" if span == "strand" else "") + "_paper"
            rows = [dict(r) for r in s.db.execute(q, (span, base))]
            for key, g in sorted(series_by(rows, ("rho_m", "f0")).items()):
                xs = [p["W"] for p in g]
                ys = [p["G_G0"] for p in g]
                es = [p["G_G0_se"] for p in g]
                lab = r"$\rho_M$ = %g, $f_0$ = %.3g ($\sigma_M$ = %.2g)" % (
                    key[0], key[1], g[0]["sigma_m"])
                line = self.errorbar(ax, xs, ys, es, fmt="o", label=lab)
                fit = fit_inverse_w(xs, ys, es)
                if fit:
                    ws = [xs[0] * (xs[-1] / xs[0]) ** (k / 40) for k in range(41)]
                    ax.plot(ws, [fit[0] + fit[1] / w for w in ws], "--", lw=1,
                            color=line[0].get_color())
                data["series"].append({"span": span, "rho_m": key[0], "f0": key[1], "W": xs,
                                       "G_G0": ys, "G_G0_se": es, "n": [p["n"] for p in g],
                                       "fit_G_inf_b": fit})
            w_axis(ax)
            ax.set_yscale("log")
            ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator([1, 1.5, 2, 3, 4, 6, 8, 10]))
            ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_ylabel(r"$G/G_0$")
            ax.set_title("finite size, dipole motors, %s span: Q = 1/4, $\kappa$ = 1e-3" % span,
                         fontsize=9)
            ax.plot([], [], "--", color="0.3", lw=1, label=r"fit $G_\infty + b/W$ (3+ sizes)")
            # below the panel: inside, it hid the points at W = 32 and 64
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
        # one point per size, so that each network counts once (docs/REPRODUCTION_QUERIES.md, pW)
        g0 = """SELECT p.W, count(*) AS n, avg(s.G0) AS G0, avg(s.G0 * s.G0) AS G02
                FROM results s JOIN realizations r ON r.id = s.realization_id
                JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id
                WHERE ((c.name IN ('finite_size_paper', 'fig4_motor_density_paper')
                        AND p.motor_span = 'segment')
                       OR (c.name = 'finite_size_128' AND p.motor_span = 'strand'))
                AND r.status = 'done' AND p.rho_m = 0.061
                AND abs(p.f0 - 0.01) < 1e-9 GROUP BY p.W ORDER BY p.W"""
        rows = list(s.db.execute(g0))
        xs = [r["W"] for r in rows]
        ys = [r["G0"] for r in rows]
        es = [math.sqrt(max(r["G02"] - r["G0"] ** 2, 0) / (r["n"] - 1)) if r["n"] > 1 else 0.0
              for r in rows]
        ax = axes[0][2]
        self.errorbar(ax, xs, ys, es, fmt="s-", color="0.3", label=r"passive $G_0$")
        data["G0"] = {"W": xs, "G0": ys, "G0_se": es, "n": [r["n"] for r in rows]}
        w_axis(ax)
        ax.set_ylabel(r"$G_0$ ($\mu$)")
        ax.set_title(r"the passive networks: Q = 1/4, $\kappa$ = 1e-3", fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        self.save(fig, "finite_size", data)


def fit_inverse_w(ws, ys, es):
    """(G_inf, b) of the fit y = G_inf + b / W weighted by 1 / se^2 over three or more sizes
    (the fit of docs/REPRODUCTION_QUERIES.md, pW), else None."""
    pts = [(1.0 / w, y, 1.0 / (e * e)) for w, y, e in zip(ws, ys, es) if e and e > 0]
    if len(pts) < 3:
        return None
    S = sum(p[2] for p in pts)
    Sx = sum(p[2] * p[0] for p in pts)
    Sy = sum(p[2] * p[1] for p in pts)
    Sxx = sum(p[2] * p[0] * p[0] for p in pts)
    Sxy = sum(p[2] * p[0] * p[1] for p in pts)
    d = S * Sxx - Sx * Sx
    return ((Sxx * Sy - Sx * Sxy) / d, (S * Sxy - Sx * Sy) / d)


def read_xyz(path):
    """Crosslinks (x, y) with their non-affine vectors, and motor ends, from draw --xyz."""
    with open(path) as f:
        n = int(f.readline())
        head = f.readline()
        lat = head.split('Lattice="')[1].split('"')[0].split()
        props = head.split("Properties=")[1].split()[0].split(":")
        cols, k = {}, 0
        for i in range(0, len(props), 3):
            cols[props[i]] = k
            k += int(props[i + 2])
        out = {"x": [], "y": [], "u": [], "v": [], "Lx": float(lat[0]), "Ly": float(lat[4]),
               "motor_xy": ([], [])}
        for _ in range(n):
            t = f.readline().split()
            x, y = float(t[cols["pos"]]), float(t[cols["pos"] + 1])
            if int(t[cols["motor"]]):
                out["motor_xy"][0].append(x)
                out["motor_xy"][1].append(y)
            if int(t[cols["crosslink"]]) and "nonaffine" in cols:
                out["x"].append(x)
                out["y"].append(y)
                out["u"].append(float(t[cols["nonaffine"]]))
                out["v"].append(float(t[cols["nonaffine"] + 1]))
    uu = [a * a + b * b for a, b in zip(out["u"], out["v"])]
    out["Gamma"] = sum(uu) / len(uu) if uu else float("nan")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--db", required=True, help="the motornet SQLite store")
    ap.add_argument("--out", required=True, help="directory for figN.png / figN.svg")
    ap.add_argument("--scale", choices=sorted(Store.SUFFIX), default="full",
                    help="which campaigns: full (jobs/figN_*.yaml), ci (*_ci), paper (*_paper)")
    ap.add_argument("--ci", action="store_true", help="the same as --scale ci")
    ap.add_argument("--span", choices=("segment", "strand"), default="segment",
                    help="the motor campaigns of this motor span (Figs. 4-7)")
    ap.add_argument("--dump", action="store_true", help="also write figN.json (the series)")
    ap.add_argument("--only", default="2,3,4,5,6,7", help="comma-separated figure numbers (and W: the finite-size figure, --scale paper)")
    ap.add_argument("--field", nargs=2, metavar=("PASSIVE.xyz", "ACTIVE.xyz"),
                    help="non-affine fields from motornet draw --field --xyz for Fig. 7")
    a = ap.parse_args()
    figs = Figures(Store(a.db, "ci" if a.ci else a.scale, a.span), a.out, a.dump)
    for k in a.only.split(","):
        k = k.strip()
        if k == "7":
            figs.fig7(a.field)
        elif k == "W":
            figs.finite_size()
        elif k in ("2", "3", "4", "5", "6"):
            getattr(figs, "fig" + k)()
        else:
            sys.exit("plot_figures: no figure %s (2-7, W)" % k)
    for path in figs.written:
        print(path)


if __name__ == "__main__":
    main()
