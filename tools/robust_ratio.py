#!/usr/bin/env python3
"""robust_ratio.py --db FILE CAMPAIGN - the paired ratios G/G0 and Gamma/Gamma0 of a campaign's
points with motors, robustly: per point and ratio, n, the mean +- its standard error, the
median [its 95 % percentile bootstrap interval] and the geometric mean exp(mean ln).

The numbers other than the interval are the store's view ratio_summary (schema/
*_robust_ratios.sql); the interval is motornet.robust.bootstrap_median_interval over the
view realization_ratio in realization order (10000 resamples, seed 1). The store is opened
read-only; a store of an older schema (without the views) gets them as temporary views from
the schema file, so a running campaign's store can be read as it is. Exit status 2 on a
missing file or unknown campaign.
"""
import argparse
import glob
import os
import sqlite3
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src", "python"))
from motornet.robust import (BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED,  # noqa: E402
                             bootstrap_median_interval)

RATIOS = (("G/G0", "G_G0", "G"), ("Gamma/Gamma0", "Gamma_Gamma0", "Gamma"))


def store_open(path):
    """The store read-only, with the views realization_ratio and ratio_summary."""
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    have = db.execute("SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name IN "
                      "('realization_ratio', 'ratio_summary')").fetchone()[0]
    if have < 2:
        files = sorted(glob.glob(os.path.join(ROOT, "schema", "*_robust_ratios.sql")))
        with open(files[-1], encoding="utf-8") as f:
            sql = f.read().replace("CREATE VIEW ", "CREATE TEMP VIEW ")
        try:
            db.executescript(sql)
        except sqlite3.Error as e:
            raise SystemExit(f"robust_ratio: {path}: cannot add the ratio views ({e}): "
                             "a store older than schema version 5")
    return db


def point_lines(db, campaign):
    """One line per point and ratio of the campaign."""
    rows = db.execute("SELECT * FROM ratio_summary WHERE campaign = ? "
                      "ORDER BY motor_span, rho_m, f0, kappa, Q, W, point_id", (campaign,))
    cols = [d[0] for d in rows.description]
    lines = []
    for row in rows.fetchall():
        r = dict(zip(cols, row))
        head = (f"W {r['W']} rho_M {r['rho_m']:g} f0 {r['f0']:g} kappa {r['kappa']:g} "
                f"span {r['motor_span']}")
        for label, col, q in RATIOS:
            n = r[f"n_{q}"]
            if not n:
                continue
            vals = [v for (v,) in db.execute(
                f"SELECT {col} FROM realization_ratio WHERE point_id = ? AND {col} IS NOT NULL "
                "ORDER BY idx, realization_id", (r["point_id"],))]
            lo, hi = bootstrap_median_interval(vals)
            se = r[f"{col}_se"]
            se_s = f"{se:.3g}" if se is not None else "-"
            geo = r[f"{col}_geo"]
            geo_s = f"{geo:.4g}" if geo is not None else "-"
            lines.append(f"{head}  {label:12s} n {n:3d}  mean {r[f'{col}_mean']:.4g} +- {se_s}"
                         f"  median {r[f'{col}_median']:.4g} [{lo:.4g}, {hi:.4g}]"
                         f"  exp(mean ln) {geo_s}")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--db", required=True, help="the results store")
    ap.add_argument("campaign", help="campaign name")
    a = ap.parse_args()
    if not os.path.isfile(a.db):
        print(f"robust_ratio: {a.db}: no such file", file=sys.stderr)
        return 2
    db = store_open(a.db)
    names = [n for (n,) in db.execute("SELECT name FROM campaigns ORDER BY name")]
    if a.campaign not in names:
        print(f"robust_ratio: {a.db}: no campaign '{a.campaign}' (campaigns: "
              f"{', '.join(names)})", file=sys.stderr)
        return 2
    print(f"# {a.campaign}: median interval: percentile bootstrap, {BOOTSTRAP_RESAMPLES} "
          f"resamples, seed {BOOTSTRAP_SEED}")
    for line in point_lines(db, a.campaign):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
