"""core.py - one realization in process: realize() runs the C core as `motornet realize` does
and returns a Result, its JSON fields and its network as numpy arrays."""
import json
import math
import numbers

import numpy as np

from . import _lib, params

# Keywords whose option is not the keyword with "_" as "-".
_OPTION = {"n_sub": "subdiv"}
# Flags: keyword -> (the option, the value that gives it).
_FLAGS = {"relax": ("--no-relax", False), "field": ("--field", True), "json": ("--json", True)}


def _text(value):
    """An option's value as the command line writes it: numbers exactly (repr of a float is
    the shortest text that reads back as the same double)."""
    if isinstance(value, bool):
        raise TypeError("a bool is no number (got %r)" % value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return str(value)


def options(**kw):
    """The arguments of `motornet realize` that the keywords stand for: `rho_m=0.061` is
    `--rho-m=0.061`, `n_sub=4` `--subdiv=4`, `measure=("linear", "nonaffine")`
    `--measure=linear,nonaffine`, `ramp=(1e-3, 1, 20, "log")` `--ramp=0.001:1:20:log`,
    `relax=False` `--no-relax`, `field=True` `--field`. A parameter may be named as the job
    file names it (rho_M for rho_m: motornet.params)."""
    args = []
    for key, value in kw.items():
        key = params.column(key)
        if key in _FLAGS:
            flag, on = _FLAGS[key]
            if bool(value) == on:
                args.append(flag)
            continue
        if key == "measure" and not isinstance(value, str):
            value = ",".join(value) if value else "none"
        elif key == "ramp" and not isinstance(value, str):
            value = ":".join(_text(v) for v in value)
        else:
            value = _text(value)
        args.append("--%s=%s" % (_OPTION.get(key, key.replace("_", "-")), value))
    return args


def _nan_for_null(d):
    return {k: (math.nan if v is None else v) for k, v in d.items()}


class Result:
    """One realization: every field of `motornet realize`'s JSON by the same name (r["G"] or
    r.G; JSON null is nan), the JSON text itself (r.json), and the network at the final state:

    positions      (n_nodes, 2) x, y at strain gamma (box: Lx, Ly, gamma)
    crosslink      (n_nodes,) bool
    node_filament  (n_nodes,) filament piece of each node
    bonds          (n_bonds, 2) node pairs; bond_shift (n_bonds, 2) periodic image of the second
    bond_filament  (n_bonds,) filament piece of each bond
    motors         (n_motors, 2) node pairs; motor_shift (n_motors, 2)
    motor_length   (n_motors,) span m in l0; motor_folded (n_motors,) bool, |r_ij| < 0.3 m l0
    nonaffine      (n_crosslinks, 4) x, y, dx/dgamma, dy/dgamma (with measure nonaffine)
    ramp           structured array gamma, sigma, K, energy, bend_fraction (with a ramp)
    """

    def __init__(self, ffi, lib, res):
        v = ffi.new("mn_view *")
        lib.mn_result_view(res, v)
        self.json = ffi.string(v.json).decode()
        self._fields = json.loads(self.json, object_hook=_nan_for_null)
        self.Lx, self.Ly, self.gamma = v.Lx, v.Ly, v.gamma

        def array(ptr, n, dtype, shape=None):
            a = np.frombuffer(ffi.buffer(ptr, n * np.dtype(dtype).itemsize), dtype=dtype).copy() \
                if n else np.zeros(0, dtype)
            return a.reshape(shape) if shape else a

        def pairs(a, b, n):
            return np.column_stack([array(a, n, np.intc), array(b, n, np.intc)]) if n else \
                np.zeros((0, 2), np.intc)

        self.positions = array(v.pos, 2 * v.n_nodes, np.float64, (-1, 2))
        self.crosslink = array(v.is_crosslink, v.n_nodes, np.uint8).astype(bool)
        self.node_filament = array(v.node_fil, v.n_nodes, np.intc)
        self.bonds = pairs(v.bond_a, v.bond_c, v.n_bonds)
        self.bond_shift = pairs(v.bond_nx, v.bond_ny, v.n_bonds)
        self.bond_filament = array(v.bond_fil, v.n_bonds, np.intc)
        self.motors = pairs(v.motor_i, v.motor_j, v.n_motors)
        self.motor_shift = pairs(v.motor_nx, v.motor_ny, v.n_motors)
        self.motor_length = array(v.motor_len, v.n_motors, np.intc)
        self.motor_folded = array(v.motor_folded, v.n_motors, np.uint8).astype(bool)
        self.nonaffine = array(v.na_field, 4 * v.n_na, np.float64, (-1, 4))
        names = ["gamma", "sigma", "K", "energy", "bend_fraction"]
        self.ramp = array(v.curve, 5 * v.n_curve, np.float64).view(
            [(k, np.float64) for k in names]).reshape(-1)

    def __getitem__(self, key):
        return self._fields[key]

    def __getattr__(self, key):
        try:
            return self.__dict__["_fields"][key]
        except KeyError:
            raise AttributeError(key) from None

    def __contains__(self, key):
        return key in self._fields

    def keys(self):
        return self._fields.keys()

    def __repr__(self):
        f = self._fields
        return ("<motornet.Result W=%d Q=%g kappa=%g rho_m=%g f0=%g %s/%s seed=%d: G=%.6g G0=%.6g "
                "%s>" % (f["W"], f["Q"], f["kappa"], f["rho_m"], f["f0"], f["motor"],
                         f["motor_span"], f["seed"], f["G"], f["G0"], f["stop_reason"]))


def _call(run):
    """Runs run(ffi, lib, out, err), which calls an entry point, into a Result; a bad
    parameter raises ValueError and a failed realization RuntimeError, with the core's
    message."""
    ffi, lib = _lib.load()
    out = ffi.new("mn_result **")
    err = ffi.new("char[]", 1024)
    rc = run(ffi, lib, out, err)
    if rc != lib.MN_OK:
        message = ffi.string(err).decode()
        raise (ValueError if rc == lib.MN_EPARAM else RuntimeError)(message)
    try:
        return Result(ffi, lib, out[0])
    finally:
        lib.mn_result_free(out[0])


def realize(**kw):
    """One realization, as `motornet realize` with the options options(**kw) runs it (the
    same code: the same bytes). Its defaults are the command's (W = 16, Q = 0.25,
    kappa = 1e-3, seed = 1, no motors, measure linear). Bad parameters raise ValueError with
    the core's message; the C call releases the GIL, so threads run realizations at once."""
    args = options(**kw)

    def run(ffi, lib, out, err):
        texts = [ffi.new("char[]", a.encode()) for a in args]
        argv = ffi.new("const char *[]", texts) if texts else ffi.NULL
        return lib.mn_realize(len(texts), argv, out, err, len(err))
    return _call(run)


def realize_stored(yaml_texts, point_hash, seed, field=False):
    """A stored realization run again as `motornet draw --db` does (Store.network)."""
    def run(ffi, lib, out, err):
        texts = [ffi.new("char[]", y.encode()) for y in yaml_texts]
        yaml = ffi.new("const char *[]", texts)
        return lib.mn_realize_stored(len(texts), yaml, point_hash.encode(), seed, int(field),
                                     out, err, len(err))
    return _call(run)


def version():
    """The library's version (that of `motornet --version`)."""
    ffi, lib = _lib.load()
    return ffi.string(lib.mn_version()).decode()
