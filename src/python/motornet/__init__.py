"""motornet - 2D stiff-filament networks with molecular motors, from Python (docs/PYTHON.md).

    import motornet
    r = motornet.realize(W=16, rho_m=0.061, f0=0.02)   # one realization, in process
    r.G, r.G0, r.positions, r.motors
    s = motornet.Store("results.db")                    # a campaign store, read-only
    s.points("quick")                                   # a pandas DataFrame

Importing motornet loads nothing beyond the standard library: numpy and pandas come with the
first use of realize or Store, the C library (build/libmotornet.so) with the first
realization, so that motornet.plot, motornet.params and Store's tables work without it.
"""
import importlib

# The package's names and the modules that define them, imported on first use.
_EXPORTS = {"Result": "core", "options": "core", "realize": "core", "version": "core",
            "Store": "store"}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module("." + _EXPORTS[name], __name__), name)
    raise AttributeError("module 'motornet' has no attribute '%s'" % name)


def __dir__():
    return sorted(list(globals()) + __all__)
