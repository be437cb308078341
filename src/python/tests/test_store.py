"""motornet.Store on the quick campaign (3 realizations a point): its DataFrames against the
store's own `summary --csv` and `status`, the realizations against the points, .network(id)
against the stored results and `draw --db`; what it refuses; and the package without the C
library (the store's tables and the import need none)."""
import csv
import io
import json
import math
import os
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

import motornet
from conftest import ROOT, cli


@pytest.fixture(scope="module")
def store(quick_store):
    return motornet.Store(quick_store[0])


def number(text):
    return math.nan if text == "" else float(text)


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_points_are_summary_csv(quick_store, store):
    rows = list(csv.DictReader(io.StringIO(quick_store[1])))
    pts = store.points("quick")
    assert len(rows) == len(pts) == 7
    for row, (_, p) in zip(rows, pts.iterrows()):  # the same rows in the same order
        for key in ("W", "Q", "kappa", "rho_M", "f0", "n_sub", "n", "n_unstable", "G", "G_se",
                    "G_G0", "G_G0_se") + (("point_id",) if "point_id" in row else ()):
            assert same(float(p[key]), number(row[key])), (key, p[key], row[key])
        assert (p["campaign"], p["motor"], p["motor_span"]) == (
            row["campaign"], row["motor"].split("/")[0], row.get("motor_span", "segment"))
    assert (pts["n"] == 3).all() and (pts["failed"] == 0).all() and (pts["pending"] == 0).all()
    assert (pts["measure"] == "linear").all()  # the relaxer is a budget, not a point's
    assert (pts["sigma_M"] == pts["rho_M"] * pts["f0"]).all()


def test_realizations_make_the_points(store):
    real = store.realizations("quick")
    pts = store.points("quick").set_index("point_id")
    assert len(real) == 21 and (real["status"] == "done").all()
    for pid, group in real.groupby("point_id"):
        stable = group[group["shear_unstable"] == 0]
        assert len(group) == pts.loc[pid, "n"]
        assert len(group) - len(stable) == pts.loc[pid, "n_unstable"]
        assert stable["G"].mean() == pytest.approx(pts.loc[pid, "G"], rel=1e-14)
        assert (stable["G"] / stable["G0"]).mean() == pytest.approx(pts.loc[pid, "G_G0"],
                                                                    rel=1e-14)
        assert sorted(group["idx"]) == [0, 1, 2]
    assert real["seed"].dtype == np.uint64


def test_campaigns(store):
    c = store.campaigns()
    assert list(c["campaign"]) == ["quick"]
    row = c.iloc[0]
    assert (row["points"], row["realizations"], row["done"], row["failed"]) == (7, 21, 21, 0)
    assert (row["adaptive"], row["min"], row["max"]) == (0, 3, 3)


def test_network_reproduces_the_store(quick_store, store, tmp_path):
    real = store.realizations("quick")
    for k in (1, 20):  # a passive network and one with f0 = 0.03
        row = real.iloc[k]
        r = store.network(row["realization_id"])
        assert r.G == row["G"] and r.G0 == row["G0"] and r.seed == row["seed"]
        assert (r.f0, r.rho_m, r.W) == (row["f0"], row["rho_M"], row["W"])
        assert r.folded_fraction == row["folded_fraction"] and r.n_motors == row["n_motors"]
    assert real.iloc[20]["f0"] == 0.03 and r.n_motors > 0
    # the same realization as `draw --db` rebuilds it, with the non-affine field
    f = store.network(row["realization_id"], field=True)
    _, out, _ = cli("draw", "--db", quick_store[0], "--realization", str(row["realization_id"]),
                    "--field", "--no-png", "--out", str(tmp_path / "n.svg"))
    drawn = json.loads(out)
    assert (f.G, f.G0, f.Gamma, f.folded_fraction) == (drawn["G"], drawn["G0"], drawn["Gamma"],
                                                       drawn["folded_fraction"])
    assert f.G == r.G and len(f.nonaffine) == f.n_crosslinks


def test_refusals(store, tmp_path):
    with pytest.raises(FileNotFoundError):
        motornet.Store(str(tmp_path / "none.db"))
    (tmp_path / "text.db").write_text("not a database\n" * 100)
    with pytest.raises(ValueError, match="not a motornet store"):
        motornet.Store(str(tmp_path / "text.db"))
    sqlite3.connect(str(tmp_path / "empty.db")).execute("CREATE TABLE t (x)")
    with pytest.raises(ValueError, match="not a motornet store"):
        motornet.Store(str(tmp_path / "empty.db"))
    with pytest.raises(KeyError, match="campaign 'quik' is not in .*it holds: quick"):
        store.points("quik")
    with pytest.raises(KeyError, match="no realization with id 999"):
        store.network(999)


def test_read_only(quick_store):
    before = os.stat(quick_store[0]).st_mtime_ns
    with motornet.Store(quick_store[0]) as s:
        with pytest.raises(sqlite3.OperationalError, match="readonly"):
            s._reader.db.execute("DELETE FROM results")
    assert os.stat(quick_store[0]).st_mtime_ns == before


def test_import_needs_no_library(quick_store):
    """Without build/libmotornet.so: `import motornet` loads nothing beyond the standard
    library, the store's tables work, and realize says what to build."""
    code = ("import sys, motornet\n"
            "print(sorted({'numpy', 'pandas', 'cffi'} & set(sys.modules)))\n"
            "print(len(motornet.Store(%r).points()))\n"
            "try:\n    motornet.realize(W=8)\n"
            "except ImportError as e:\n    print('ImportError', e)\n" % quick_store[0])
    env = dict(os.environ, MOTORNET_LIB="/nonexistent/libmotornet.so",
               PYTHONPATH=os.path.join(ROOT, "src", "python"))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[:2] == ["[]", "7"]
    assert lines[2].startswith("ImportError /nonexistent/libmotornet.so is not built: run `make")


def test_curves_are_the_ramps(tmp_path):
    """A small ramp campaign: Store.curves holds, per realization, the curve that
    motornet.realize computes with the realization's seed (to the last bit)."""
    job = tmp_path / "ramp.yaml"
    job.write_text("name: ramp\nW: 8\nrho_M: 0.1\nf0: [0, 0.02]\nrealizations: 2\n"
                   "measure: [linear, ramp]\nramp: {min: 1e-3, max: 1, steps: 4}\n")
    db = str(tmp_path / "ramp.db")
    cli("run", str(job), "--db", db, "--quiet")
    s = motornet.Store(db)
    cu = s.curves("ramp")
    assert len(cu) == 4 * 4 and list(cu["step"][:4]) == [0, 1, 2, 3]
    pts = s.points("ramp")
    assert list(pts["ramp_steps"]) == [4, 4] and list(pts["ramp_spacing"]) == ["log", "log"]
    for rid, c in cu.groupby("realization_id"):
        r = motornet.realize(W=8, rho_m=0.1, f0=c["f0"].iloc[0], seed=int(c["seed"].iloc[0]),
                             ramp=(1e-3, 1, 4, "log"))
        for k in ("gamma", "sigma", "K", "energy", "bend_fraction"):
            assert list(r.ramp[k]) == list(c[k]), (rid, k)


def test_plot_is_the_plot_tools(quick_store, store):
    """Store.plot draws, through motornet.plot, the series that tools/plot_campaign.py draws
    from the same store: the same points, values and error bars."""
    from motornet import plot

    fig = store.plot("quick", x="f0", y="G_G0")
    rows, _ = plot.campaign_rows(quick_store[0], "quick")
    tool = plot.curves(rows, "f0", "G_G0")
    (key, pts), = tool.series
    line = fig.axes[0].lines[0]
    assert list(line.get_xdata()) == [p[0] for p in pts]
    assert list(line.get_ydata()) == [p[1] for p in pts]
    assert fig.motornet_layout["n_series"] == 1
    with pytest.raises(plot.PlotError, match="f0 varies too"):
        store.plot("quick", x="rho_M")


def test_schema_version():
    """The package reads the schema the program writes: one version per schema/*.sql."""
    import glob
    from motornet import store
    n = len(glob.glob(os.path.join(ROOT, "schema", "[0-9][0-9][0-9]_*.sql")))
    assert store.SCHEMA_VERSION == n, "schema/ has %d migrations: bump SCHEMA_VERSION" % n
