"""motornet.realize against `motornet realize`: the same JSON to the last bit (but wall_s) for
passive networks, both motor models, both spans, a ramp and the non-affine field; its arrays
against the JSON; bad parameters as ValueError with the command's message; a thread pool gives
the serial results."""
import concurrent.futures
import json
import math

import numpy as np
import pytest

import motornet
from conftest import cli, without_wall

# (keywords, the same as options of motornet realize)
CASES = {
    "passive": (dict(W=8, seed=3), ["--W", "8", "--seed", "3"]),
    "dipole segment": (dict(W=12, seed=5, rho_m=0.061, f0=0.02),
                       ["--W", "12", "--seed", "5", "--rho-m", "0.061", "--f0", "0.02"]),
    "dipole strand": (dict(W=12, seed=5, rho_m=0.061, f0=0.02, motor_span="strand"),
                      ["--W", "12", "--seed", "5", "--rho-m", "0.061", "--f0", "0.02",
                       "--motor-span", "strand"]),
    "restlength segment": (dict(W=8, seed=2, rho_m=0.1, f0=0.05, motor="restlength"),
                           ["--W", "8", "--seed", "2", "--rho-m", "0.1", "--f0", "0.05",
                            "--motor", "restlength"]),
    "restlength strand, n_sub 3": (
        dict(W=8, seed=2, rho_m=0.1, f0=0.05, motor="restlength", motor_span="strand", n_sub=3),
        ["--W", "8", "--seed", "2", "--rho-m", "0.1", "--f0", "0.05", "--motor", "restlength",
         "--motor-span", "strand", "--subdiv", "3"]),
    "ramp": (dict(W=8, seed=4, ramp=(1e-3, 1, 6, "log")),
             ["--W", "8", "--seed", "4", "--ramp", "1e-3:1:6:log"]),
    "nonaffine field": (dict(W=8, seed=3, rho_m=0.061, f0=0.02, measure=("linear", "nonaffine"),
                             field=True),
                        ["--W", "8", "--seed", "3", "--rho-m", "0.061", "--f0", "0.02",
                         "--measure", "linear,nonaffine", "--field"]),
    "unrelaxed, sheared": (dict(W=8, seed=3, relax=False, gamma=0.02),
                           ["--W", "8", "--seed", "3", "--no-relax", "--gamma", "0.02"]),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    kw, args = CASES[request.param]
    return motornet.realize(**kw), cli("realize", *args)[1]


def test_json_is_the_commands(case):
    r, text = case
    assert without_wall(r.json) == without_wall(text)
    cli_fields = json.loads(text)
    for key, value in cli_fields.items():
        if key != "wall_s" and isinstance(value, float):
            assert r[key] == value and getattr(r, key) == value, key


def test_arrays_are_the_json(case):
    r, _ = case
    assert r.positions.shape == (r.n_nodes, 2)
    assert r.bonds.shape == r.bond_shift.shape == (r.n_bonds, 2)
    assert r.bonds.min() >= 0 and r.bonds.max() < r.n_nodes
    assert r.crosslink.sum() == r.n_crosslinks
    assert len(np.unique(r.bond_filament)) == r.n_filaments
    assert r.motors.shape == (r.n_motors, 2) and r.crosslink[r.motors].all()
    if r.n_motors:
        assert r.motor_folded.mean() == r.folded_fraction
        assert r.motor_length.mean() == r.motor_length_mean
        # the folded flags from the positions: |r_ij| < 0.3 m l0 in the sheared periodic box
        i, j = r.motors.T
        nx, ny = r.motor_shift.T
        d = r.positions[j] - r.positions[i]
        d[:, 0] += nx * r.Lx + ny * r.gamma * r.Ly
        d[:, 1] += ny * r.Ly
        assert ((np.hypot(*d.T) < 0.3 * r.motor_length) == r.motor_folded).all()
    # bonds are near their rest length s = 1 / n_sub in a relaxed or barely sheared state
    a, c = r.bonds.T
    nx, ny = r.bond_shift.T
    d = r.positions[c] - r.positions[a]
    d[:, 0] += nx * r.Lx + ny * r.gamma * r.Ly
    d[:, 1] += ny * r.Ly
    assert np.allclose(np.hypot(*d.T), 1 / r.n_sub, rtol=0.1)


def test_ramp_and_field(case):
    r, text = case
    fields = json.loads(text)
    if "curve" in fields:
        assert len(r.ramp) == len(fields["curve"]) == 6
        for row, c in zip(r.ramp, fields["curve"]):
            for k in ("gamma", "sigma", "K", "energy", "bend_fraction"):
                assert row[k] == c[k]
    else:
        assert len(r.ramp) == 0
    if "nonaffine_field" in fields:  # printed with 9 digits
        assert r.nonaffine.shape == (r.n_crosslinks, 4)
        assert [[float("%.9g" % x) for x in row] for row in r.nonaffine] == \
            fields["nonaffine_field"]
        assert r["nonaffine_field"] == fields["nonaffine_field"]
    elif not math.isnan(r.Gamma):
        assert False, "Gamma without the field"


# Bad parameters: keywords, and the same as options. Each raises ValueError with the message
# the command prints after "motornet realize: ".
BAD = [
    (dict(W=7), ["--W", "7"]),
    (dict(W=8.5), ["--W", "8.5"]),
    (dict(Q=1), ["--Q", "1"]),
    (dict(kappa=-1e-3), ["--kappa", "-1e-3"]),
    (dict(kappa=math.nan), ["--kappa", "nan"]),
    (dict(rho_m=-0.1), ["--rho-m", "-0.1"]),
    (dict(f0=2), ["--f0", "2"]),
    (dict(motor="kinesin"), ["--motor", "kinesin"]),
    (dict(motor_span="filament"), ["--motor-span", "filament"]),
    (dict(n_sub=0), ["--subdiv", "0"]),
    (dict(method="bfgs"), ["--method", "bfgs"]),
    (dict(fallback="cg"), ["--fallback", "cg"]),
    (dict(ftol=0), ["--ftol", "0"]),
    (dict(perturb=0.5), ["--perturb", "0.5"]),
    (dict(max_iter=-1), ["--max-iter", "-1"]),
    (dict(measure=("linear", "stress")), ["--measure", "linear,stress"]),
    (dict(ramp=(0.5, 0.1, 10)), ["--ramp", "0.5:0.1:10"]),
    (dict(ramp=(1e-3, 1, 1)), ["--ramp", "1e-3:1:1"]),
    (dict(ramp="1e-3:1"), ["--ramp", "1e-3:1"]),
    (dict(max_memory=-1), ["--max-memory", "-1"]),
    (dict(W=8, gamma=math.inf), ["--W", "8", "--gamma", "inf"]),
    (dict(fo=0.01), ["--fo", "0.01"]),
]


@pytest.mark.parametrize("kw,args", BAD, ids=[str(kw) for kw, _ in BAD])
def test_bad_parameters(kw, args):
    status, out, err = cli("realize", *args, check=False)
    assert status == 2 and out == "" and err.startswith("motornet realize: ")
    with pytest.raises(ValueError) as e:
        motornet.realize(**kw)
    assert str(e.value) == err[len("motornet realize: "):].rstrip("\n")


def test_failed_realization_is_runtime_error():
    status, _, err = cli("realize", "--W", "8", "--rho-m", "5", check=False)
    assert status == 1
    with pytest.raises(RuntimeError) as e:
        motornet.realize(W=8, rho_m=5)
    assert str(e.value) == err[len("motornet realize: "):].rstrip("\n")


def test_thread_pool_gives_the_serial_results():
    kws = [dict(W=12, seed=s, rho_m=0.061, f0=0.02, motor_span=span)
           for s in (1, 2, 3) for span in ("segment", "strand")]
    serial = [motornet.realize(**kw) for kw in kws]
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
        threaded = list(pool.map(lambda kw: motornet.realize(**kw), kws))
    for a, b in zip(serial, threaded):
        assert without_wall(a.json) == without_wall(b.json)
        assert (a.positions == b.positions).all() and (a.motors == b.motors).all()
    assert len({r.G for r in serial}) == len(kws)  # six different networks


def test_options_are_the_commands():
    assert motornet.options(W=16, rho_m=0.061, n_sub=4, measure=("linear", "ramp"),
                            ramp=(1e-3, 1, 20, "log"), relax=False, field=True) == [
        "--W=16", "--rho-m=0.061", "--subdiv=4", "--measure=linear,ramp",
        "--ramp=0.001:1:20:log", "--no-relax", "--field"]
    assert motornet.options(rho_M=0.1) == motornet.options(rho_m=0.1) == ["--rho-m=0.1"]


def test_the_call_releases_the_gil():
    """While a worker thread is inside one realization, the main thread runs: it counts far
    more than while the same entry point is called through ctypes.PyDLL, which holds the GIL
    (measured: 1.4e7 against 5.4e4 at W = 24; either is counted over the same call)."""
    import ctypes
    import threading
    import time

    from motornet import _lib

    def count_during(call):
        """Iterations of this thread's loop inside the call's time window. While the call
        holds the GIL this thread runs there only in the switch intervals around it (a few
        ms); while the call has released it, all along the call (a second at W = 24)."""
        window, stamps = [], []
        done = threading.Event()

        def worker():
            window.append(time.perf_counter())
            call()
            window.append(time.perf_counter())
            done.set()

        t = threading.Thread(target=worker)
        t.start()
        while not done.is_set():
            stamps.append(time.perf_counter())
        t.join()
        return sum(1 for x in stamps if window[0] < x < window[1])

    args = [a.encode() for a in motornet.options(W=24, seed=1, rho_m=0.061, f0=0.02)]
    lib = ctypes.PyDLL(_lib.paths()[0])

    def held():
        argv = (ctypes.c_char_p * len(args))(*args)
        out, err = ctypes.c_void_p(), ctypes.create_string_buffer(512)
        assert lib.mn_realize(len(args), argv, ctypes.byref(out), err, 512) == 0
        lib.mn_result_free(out)

    released = count_during(lambda: motornet.realize(W=24, seed=1, rho_m=0.061, f0=0.02))
    assert released > 20 * count_during(held)
