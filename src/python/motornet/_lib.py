"""_lib.py - build/libmotornet.so through cffi (ABI mode), loaded on first use.

The declarations are include/motornet_api.h itself, less its preprocessor lines, so the
binding and the library cannot disagree. cffi releases the GIL for the length of every C call,
so realizations on several Python threads run at once.
"""
import os
import threading

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
_lock = threading.Lock()
_loaded = None


def paths():
    """The shared library ($MOTORNET_LIB, else build/libmotornet.so of the repository that
    holds this package) and the repository's include/motornet_api.h."""
    lib = os.environ.get("MOTORNET_LIB") or os.path.join(_ROOT, "build", "libmotornet.so")
    return lib, os.path.join(_ROOT, "include", "motornet_api.h")


def load():
    """(ffi, lib), loading the library the first time."""
    global _loaded
    with _lock:
        if _loaded is None:
            import cffi
            lib_path, header = paths()
            if not os.path.exists(lib_path):
                raise ImportError("%s is not built: run `make build/libmotornet.so` (or `make "
                                  "python`) in %s" % (lib_path, _ROOT))
            with open(header) as f:
                cdef = "".join(line for line in f if not line.lstrip().startswith("#"))
            ffi = cffi.FFI()
            ffi.cdef(cdef)
            _loaded = (ffi, ffi.dlopen(lib_path))
        return _loaded
