#!/bin/sh
# check_python.sh - the Python package (src/python/motornet, docs/PYTHON.md) by its pytest suite
# (src/python/tests) against $MOTORNET: motornet.realize gives `motornet realize`'s JSON to the
# last bit (passive, both motor models, both spans, a ramp, the non-affine field) and raises
# ValueError with its messages; a thread pool gives the serial results; motornet.Store's
# DataFrames equal `summary --csv` of the quick campaign and .network(id) the stored G. Needs
# build/libmotornet.so (make) and Debian's python3-cffi, -numpy, -pandas, -pytest (make deps).
# Under ASan (MOTORNET_ASAN=1) it is not run: the package loads the plain library, whose C side
# tests/test_api.c runs under the sanitizers, and the ASan binary prints the same bytes.
set -u
check_name=check_python
. tests/lib.sh
PY=${PYTHON:-/usr/bin/python3}
if [ "${MOTORNET_ASAN:-0}" = 1 ]; then
    echo "not run under ASan: tests/test_api.c is the library's C side there"; exit 0
fi
[ -f build/libmotornet.so ] || { bad "build/libmotornet.so is not built (make builds it)"; exit 1; }
"$PY" -c 'import cffi, numpy, pandas, pytest' 2>"$T/import.err" ||
    { bad "$PY lacks a module (make deps installs them): $(tail -1 "$T/import.err")"; exit 1; }
if MOTORNET=$M PYTHONPATH=src/python PYTHONDONTWRITEBYTECODE=1 \
    "$PY" -m pytest -q -p no:cacheprovider src/python/tests >"$T/pytest.log" 2>&1; then
    ok "pytest: $(tail -1 "$T/pytest.log")"
else
    bad "pytest:"; tail -n 40 "$T/pytest.log"
fi
echo "$fails failed"
[ $fails -eq 0 ]
