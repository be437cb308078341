"""motornet - 2D stiff-filament networks with molecular motors, from Python (docs/PYTHON.md).

    import motornet
    r = motornet.realize(W=16, rho_m=0.061, f0=0.02)   # one realization, in process
    r.G, r.G0, r.positions, r.motors
    s = motornet.Store("results.db")                    # a campaign store, read-only
    s.points("quick")                                   # a pandas DataFrame

The C library (build/libmotornet.so) is loaded on the first realization, not on import, so
motornet.plot and motornet.Store's tables work without it.
"""
from .core import Result, options, realize, version
from .store import Store

__all__ = ["Result", "Store", "options", "realize", "version"]
