#!/usr/bin/python3
"""accuracy.py - the speed/accuracy study of docs/ACCURACY.md.

    /usr/bin/python3 tools/accuracy.py run  [OUT]   runs motornet realize for every point (results
                                           appended to OUT/results.jsonl, default build/accuracy;
                                           points already there are skipped)
    /usr/bin/python3 tools/accuracy.py report [OUT] prints the markdown tables and draws
                                           docs/img/accuracy.png and .svg (matplotlib)

Every point is one `./build/motornet realize ... --json` process; its CPU time (user + sys
of the child, getrusage) is recorded beside realize's wall_s, because the machine is shared.
Use Debian's /usr/bin/python3 (python3-matplotlib) for the report.
"""
import json
import math
import os
import resource
import subprocess
import sys

MOTORNET = "./build/motornet"
PASSIVE = dict(name="passive W=32", W=32, extra=[])
DIPOLE = dict(name="dipole W=16", W=16,
              extra=["--rho-m", "0.061", "--f0", "0.01", "--motor", "dipole", "--motor-span", "segment"])
FTOLS = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
W_SEEDS = {16: 8, 24: 8, 32: 6, 48: 4, 64: 3, 96: 2, 128: 1}


def points():
    """(study, label, argv) for every run of the study."""
    pts = []
    for case in (PASSIVE, DIPOLE):
        base = ["--W", str(case["W"]), "--seed", "1"] + case["extra"]
        pts.append(("ref", case["name"], base + ["--method", "newton", "--ftol", "1e-13"]))
        for m in ("newton", "cg"):
            for f in FTOLS:
                pts.append(("ftol", case["name"], base + ["--method", m, "--ftol", "%g" % f]))
        for ns in (2, 4, 8):
            pts.append(("subdiv", case["name"], base + ["--subdiv", str(ns), "--ftol", "1e-10"]))
    for W, ns in W_SEEDS.items():
        for s in range(1, ns + 1):
            pts.append(("size", "passive", ["--W", str(W), "--seed", str(s), "--ftol", "1e-10"]))
    for s in range(1, 17):
        pts.append(("seeds", "passive W=32", ["--W", "32", "--seed", str(s), "--ftol", "1e-8"]))
        pts.append(("seeds", "dipole W=16", ["--W", "16", "--seed", str(s), "--ftol", "1e-8"]
                    + DIPOLE["extra"]))
    # --g-rtol 0: the study is of the tolerance itself, every run relaxed to its ftol
    common = ["--Q", "0.25", "--kappa", "1e-3", "--fd-dgamma", "0", "--max-seconds", "60",
              "--g-rtol", "0", "--json"]
    return [(st, lab, argv + common) for st, lab, argv in pts]


def run(out):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "results.jsonl")
    done = set()
    if os.path.exists(path):
        for line in open(path):
            done.add(tuple(json.loads(line)["argv"]))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with open(path, "a") as f:
        for st, lab, argv in points():
            if tuple(argv) in done:
                continue
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            p = subprocess.run([MOTORNET, "realize"] + argv, capture_output=True, text=True, env=env)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            try:
                d = json.loads(p.stdout)
            except ValueError:
                d = {"error": p.stderr.strip()}
            row = dict(study=st, label=lab, argv=argv, cpu_s=cpu, **{k: d.get(k) for k in (
                "W", "n_sub", "seed", "method", "ftol", "G", "G0", "iterations", "evaluations",
                "max_force", "converged", "stop_reason", "wall_s", "folded_fraction", "error")})
            f.write(json.dumps(row) + "\n")
            f.flush()
            print("%-6s %-13s %-60s G=%-12s cpu=%.2fs %s" % (st, lab, " ".join(argv[:8]),
                  "%.6g" % row["G"] if row["G"] is not None else None, cpu, row["stop_reason"]),
                  flush=True)


def load(out):
    return [json.loads(l) for l in open(os.path.join(out, "results.jsonl"))]


def mean_se(v):
    n = len(v)
    m = sum(v) / n
    if n < 2:
        return m, float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, sd / math.sqrt(n)


def report(out):
    rows = load(out)
    cpu_total = sum(r["cpu_s"] for r in rows)
    print("total CPU of the study: %.0f s (%.1f min), %d runs\n" % (cpu_total, cpu_total / 60, len(rows)))
    fig_data = {}

    # 1. error of G vs ftol and vs time
    print("### Error of G vs ftol (seed 1; reference newton ftol 1e-13)\n")
    print("| case | method | ftol | iterations | CPU s | max force | stop | G | rel. error of G |")
    print("|---|---|---|---|---|---|---|---|---|")
    for lab in (PASSIVE["name"], DIPOLE["name"]):
        ref = [r for r in rows if r["study"] == "ref" and r["label"] == lab][0]
        print("| %s | newton (reference) | 1e-13 | %d | %.2f | %.1e | %s | %.10g | - |" % (
            lab, ref["iterations"], ref["cpu_s"], ref["max_force"], ref["stop_reason"], ref["G"]))
        for m in ("newton", "cg"):
            pts = []
            for r in rows:
                if r["study"] == "ftol" and r["label"] == lab and r["method"] == m:
                    err = abs(r["G"] - ref["G"]) / abs(ref["G"])
                    pts.append((r["ftol"], r["cpu_s"], err))
                    print("| %s | %s | %g | %d | %.2f | %.1e | %s | %.10g | %.1e |" % (
                        lab, m, r["ftol"], r["iterations"], r["cpu_s"], r["max_force"],
                        r["stop_reason"], r["G"], err))
            fig_data[(lab, m)] = pts
    print("\ncost of this table: %.0f CPU s\n" % sum(
        r["cpu_s"] for r in rows if r["study"] in ("ref", "ftol")))

    # 2. G vs W
    print("### G vs W (passive, Q = 0.25, kappa = 1e-3, newton ftol 1e-10, seeds 1..n)\n")
    print("| W | seeds | mean G | s.e. | s.d. | CPU s per realization |")
    print("|---|---|---|---|---|---|")
    size = []
    for W in W_SEEDS:
        rs = [r for r in rows if r["study"] == "size" and r["W"] == W]
        if not rs:
            continue
        g = [r["G"] for r in rs]
        m, se = mean_se(g)
        sd = se * math.sqrt(len(g)) if len(g) > 1 else float("nan")
        c = sum(r["cpu_s"] for r in rs) / len(rs)
        size.append((W, m, se, c))
        print("| %d | %d | %.4e | %.1e | %.1e | %.2f |" % (W, len(g), m, se, sd, c))
    fig_data["size"] = size
    print("\ncost of this table: %.0f CPU s\n" % sum(r["cpu_s"] for r in rows if r["study"] == "size"))

    # 3. standard error vs number of realizations
    print("### Standard error of mean G vs number of realizations (ftol 1e-8)\n")
    print("| case | n | mean G | s.e. | relative s.e. | CPU s per realization |")
    print("|---|---|---|---|---|---|")
    for lab in ("passive W=32", "dipole W=16"):
        rs = [r for r in rows if r["study"] == "seeds" and r["label"] == lab]
        conv = [r for r in rs if r["converged"]]
        c = sum(r["cpu_s"] for r in rs) / max(len(rs), 1)
        ses = []
        for n in (2, 4, 8, 16):
            if n <= len(conv):
                m, se = mean_se([r["G"] for r in conv[:n]])
                ses.append((n, se / m))
                print("| %s | %d | %.4e | %.1e | %.2f | %.2f |" % (lab, n, m, se, se / m, c))
        print("| %s | (converged %d of %d) | | | | |" % (lab, len(conv), len(rs)))
        fig_data[("seeds", lab)] = ses
    print("\ncost of this table: %.0f CPU s\n" % sum(r["cpu_s"] for r in rows if r["study"] == "seeds"))

    # 4. n_sub
    print("### Cost of n_sub (--subdiv; seed 1, newton ftol 1e-10)\n")
    print("| case | n_sub | iterations | CPU s | stop | G | G / G(n_sub=2) | folded fraction |")
    print("|---|---|---|---|---|---|---|---|")
    for lab in (PASSIVE["name"], DIPOLE["name"]):
        rs = sorted([r for r in rows if r["study"] == "subdiv" and r["label"] == lab],
                    key=lambda r: r["n_sub"])
        g2 = rs[0]["G"]
        for r in rs:
            print("| %s | %d | %d | %.2f | %s | %.6g | %.3f | %.2f |" % (
                lab, r["n_sub"], r["iterations"], r["cpu_s"], r["stop_reason"], r["G"],
                r["G"] / g2, r["folded_fraction"] or 0))
    print("\ncost of this table: %.0f CPU s\n" % sum(r["cpu_s"] for r in rows if r["study"] == "subdiv"))
    plot(fig_data)


def plot(d):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    for (lab, m), pts in [(k, v) for k, v in d.items() if isinstance(k, tuple) and k[0] != "seeds"]:
        pts = sorted(pts)
        ls = "-" if m == "newton" else "--"
        err = [max(p[2], 1e-16) for p in pts]
        ax[0].loglog([p[0] for p in pts], err, "o" + ls, label="%s, %s" % (lab, m))
        ax[1].loglog([p[1] for p in pts], err, "o" + ls, label="%s, %s" % (lab, m))
    ax[0].set_xlabel("ftol (max force, mu)")
    ax[0].set_ylabel("|G - G_ref| / G_ref")
    ax[0].set_title("error of G vs ftol")
    ax[1].set_xlabel("CPU s per realization")
    ax[1].set_title("error of G vs time")
    ax[0].legend(fontsize=7)
    s = d["size"]
    ax[2].errorbar([p[3] for p in s], [p[1] for p in s], yerr=[0 if math.isnan(p[2]) else p[2] for p in s],
                   fmt="o-")
    for W, m, se, c in s:
        ax[2].annotate("W=%d" % W, (c, m), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax[2].set_xscale("log")
    ax[2].set_xlabel("CPU s per realization (newton, ftol 1e-10)")
    ax[2].set_ylabel("mean G (mu/l0), +- s.e.")
    ax[2].set_title("G vs W (passive, Q=0.25, kappa=1e-3)")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    os.makedirs("docs/img", exist_ok=True)
    fig.savefig("docs/img/accuracy.png", dpi=110)
    fig.savefig("docs/img/accuracy.svg")


if __name__ == "__main__":
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    cmd = sys.argv[1] if len(sys.argv) > 1 else "run"
    out = sys.argv[2] if len(sys.argv) > 2 else "build/accuracy"
    (run if cmd == "run" else report)(out)
