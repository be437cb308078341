#!/usr/bin/python3
"""Cost of the W = 64 figure set's active realizations with the present default relaxer.

Picks a stratified sample of active realizations of the figure campaigns (fig4..fig7, both
spans) of a store, reruns each with `motornet realize` on exactly its point's parameters and its
seed (one at a time, one thread, nice 5, a CPU limit), checks that the network is the stored one
(n_nodes, n_bonds, G0), and prints CPU s against the stored wall_s, the estimate for the whole
active set and how many G/G0 land on the stored minimum.

  tools/figure_cost.py [--db docs/data/figures.db] [--motornet build/motornet]
                       [--out build/figure_cost.tsv] [--limit 120] [--summary-only]

The sample: in each campaign, the active points grouped by (rho_m, kappa, Q) in ascending
order; pick j = 0..5 takes group j mod n_groups and, in it, the f0 level round(j (n_f0 - 1) / 5)
in ascending order (so every group and the whole f0 range); a campaign with a single active
point gives 2 picks of it. Each pick's realization is drawn among the point's done ones by
random.Random("24:<campaign>:<j>"). Results go to --out line by line; a rerun skips the
realizations already there (resumable).
"""
import argparse
import json
import math
import os
import random
import resource
import sqlite3
import statistics
import subprocess
import sys

CAMPAIGN_LIKE = ("fig4%paper", "fig5%paper", "fig6%paper", "fig7%paper")
PICKS = 6
FIELDS = ("rid", "campaign", "status", "cpu_s", "wall_s_stored", "iterations",
          "iterations_stored", "same_net", "G0_rel", "GG0_new", "GG0_stored")

# canonical key -> realize option (W, Q, kappa, f0, motor, motor_eps, perturb keep their names)
OPTION = {"rho_m": "--rho-m", "n_sub": "--subdiv", "fd_dgamma": "--fd-dgamma",
          "motor_span": "--motor-span", "motor_eps": "--motor-eps"}


def sample_pick(db):
    """The sample: a list of (realization id, campaign name)."""
    picks = []
    for like in CAMPAIGN_LIKE:
        for cid, name in db.execute("SELECT id, name FROM campaigns WHERE name LIKE ? "
                                    "ORDER BY name", (like,)):
            pts = db.execute("SELECT id, rho_m, kappa, Q, f0 FROM points WHERE campaign_id = ? "
                             "AND rho_m > 0 ORDER BY rho_m, kappa, Q, f0", (cid,)).fetchall()
            groups = {}
            for p in pts:
                groups.setdefault(p[1:4], []).append(p)
            keys = sorted(groups)
            n = PICKS if len(pts) > 1 else 2
            for j in range(n):
                g = groups[keys[j % len(keys)]]
                point = g[round(j * (len(g) - 1) / (PICKS - 1))] if len(g) > 1 else g[0]
                rids = [r[0] for r in db.execute(
                    "SELECT id FROM realizations WHERE point_id = ? AND status = 'done' "
                    "ORDER BY idx", (point[0],))]
                rng = random.Random("24:%s:%d" % (name, j))
                picks.append((rng.choice(rids), name))
    return picks


def realize_args(canonical, seed):
    """The realize command of a point's canonical text and a realization seed."""
    kv = dict(item.split("=", 1) for item in canonical.split(";") if item)
    args = ["--seed", str(seed), "--motor-span", kv.pop("motor_span", "segment")]
    args += ["--measure", kv.pop("measure").replace("+", ",")]
    for k, v in sorted(kv.items()):
        args += [OPTION.get(k, "--" + k), v]
    return args


def realization_run(db, motornet, rid, limit):
    """Reruns one realization; returns the FIELDS after rid, campaign."""
    canonical, seed, wall, its, nn, nb, g, g0 = db.execute(
        "SELECT p.canonical, r.seed, r.wall_s, r.iterations, r.n_nodes, r.n_bonds, s.G, s.G0 "
        "FROM realizations r JOIN points p ON p.id = r.point_id "
        "JOIN results s ON s.realization_id = r.id WHERE r.id = ?", (rid,)).fetchone()
    cmd = ["nice", "-n", "5", motornet, "realize"] + realize_args(canonical, seed)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, preexec_fn=lambda:
                          resource.setrlimit(resource.RLIMIT_CPU, (limit, limit + 5)))
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        status = "timeout" if cpu >= limit - 1 else "error%d" % proc.returncode
        return [status, "%.2f" % cpu, wall, "", its, "", "", "", g / g0]
    out = json.loads(proc.stdout)
    same = out["n_nodes"] == nn and out["n_bonds"] == nb
    return ["ok", "%.2f" % cpu, wall, out["iterations"], its, int(same),
            "%.3g" % abs(out["G0"] / g0 - 1), repr(out["G"] / out["G0"]), repr(g / g0)]


def active_counts(db):
    """Done active realizations and their stored wall_s per figure campaign."""
    rows = {}
    for like in CAMPAIGN_LIKE:
        for name, n, wall in db.execute(
                "SELECT c.name, count(*), total(r.wall_s) FROM realizations r "
                "JOIN points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id "
                "WHERE c.name LIKE ? AND p.rho_m > 0 AND r.status = 'done' GROUP BY c.name",
                (like,)):
            rows[name] = (n, wall)
    return rows


def summary_print(db, rows):
    """The table per campaign, the whole-set estimate and the G/G0 agreement."""
    counts = active_counts(db)
    ok = [r for r in rows if r["status"] == "ok"]
    cpu = [float(r["cpu_s"]) for r in rows]
    wall = [float(r["wall_s_stored"]) for r in rows]
    print("%-34s %5s %4s %8s %8s %6s" % ("campaign", "n_set", "n", "cpu_s", "wall_s", "ratio"))
    est = 0.0
    for name in sorted(counts):
        mine = [r for r in rows if r["campaign"] == name]
        c = statistics.mean(float(r["cpu_s"]) for r in mine)
        w = statistics.mean(float(r["wall_s_stored"]) for r in mine)
        est += c * counts[name][0]
        print("%-34s %5d %4d %8.1f %8.1f %6.2f" % (name, counts[name][0], len(mine), c, w, c / w))
    print("sample: %d realizations, %d ok, %d over the CPU limit or failed"
          % (len(rows), len(ok), len(rows) - len(ok)))
    print("cpu_s  mean %.1f median %.1f max %.1f; stored wall_s mean %.1f median %.1f max %.1f"
          % (statistics.mean(cpu), statistics.median(cpu), max(cpu),
             statistics.mean(wall), statistics.median(wall), max(wall)))
    ratio = sum(cpu) / sum(wall)
    print("sum cpu_s / sum stored wall_s = %.3f; median per-realization ratio %.3f"
          % (ratio, statistics.median(c / w for c, w in zip(cpu, wall))))
    its = sum(int(r["iterations"]) for r in ok) / sum(int(r["iterations_stored"]) for r in ok)
    print("iterations of the ok ones: sum new / sum stored = %.3f" % its)
    n_set = sum(n for n, _ in counts.values())
    wall_set = sum(w for _, w in counts.values())
    print("whole active set (%d realizations): per-campaign mean x count %.2f CPU h; "
          "ratio x stored wall_s %.2f h (stored %.2f h)"
          % (n_set, est / 3600, ratio * wall_set / 3600, wall_set / 3600))
    same_net = sum(int(r["same_net"]) for r in ok)
    g0max = max(float(r["G0_rel"]) for r in ok)
    rel = [abs(float(r["GG0_new"]) / float(r["GG0_stored"]) - 1) for r in ok]
    same = sum(d < 1e-6 for d in rel)
    diff = [d for d in rel if d >= 1e-6]
    print("same network %d/%d, max |G0/G0_stored - 1| %.2g" % (same_net, len(ok), g0max))
    print("G/G0 same minimum (rel diff < 1e-6) %d/%d; mean |rel diff| %.3g over all, %.3g over "
          "the %d others" % (same, len(ok), statistics.mean(rel),
                             statistics.mean(diff) if diff else 0.0, len(diff)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--db", default="docs/data/figures.db")
    ap.add_argument("--motornet", default="build/motornet")
    ap.add_argument("--out", default="build/figure_cost.tsv")
    ap.add_argument("--limit", type=int, default=120, help="CPU s per realization")
    ap.add_argument("--summary-only", action="store_true")
    a = ap.parse_args()
    db = sqlite3.connect("file:%s?mode=ro" % a.db, uri=True)
    done = {}
    if os.path.exists(a.out):
        with open(a.out) as f:
            for line in f.read().splitlines()[1:]:
                r = dict(zip(FIELDS, line.split("\t")))
                done[int(r["rid"])] = r
    else:
        with open(a.out, "w") as f:
            f.write("\t".join(FIELDS) + "\n")
    picks = sample_pick(db)
    for rid, name in picks:
        if rid in done or a.summary_only:
            continue
        vals = [rid, name] + realization_run(db, a.motornet, rid, a.limit)
        with open(a.out, "a") as f:
            f.write("\t".join(str(v) for v in vals) + "\n")
        done[rid] = dict(zip(FIELDS, [str(v) for v in vals]))
        print("\t".join(str(v) for v in vals), file=sys.stderr, flush=True)
    rows = [done[rid] for rid, _ in picks if rid in done]
    if rows:
        summary_print(db, rows)


if __name__ == "__main__":
    main()
