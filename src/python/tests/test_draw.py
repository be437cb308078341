"""motornet.draw.network on a sheared network: every bond drawn from its first node inside the
sheared box, once more from inside where it leaves the box (the box clips both), each segment
as long as its bond; a motor a segment (or two); field=True needs the non-affine field."""
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
from matplotlib.collections import LineCollection  # noqa: E402

import motornet  # noqa: E402
from motornet import draw  # noqa: E402


def inside(r, xy):
    v = xy[:, 1] / r.Ly
    u = (xy[:, 0] - v * r.gamma * r.Ly) / r.Lx
    return ((u >= 0) & (u < 1) & (v >= 0) & (v < 1)).all()


def test_network_segments():
    r = motornet.realize(W=8, seed=3, rho_m=0.1, f0=0.02, relax=False, gamma=0.3)
    ax = draw.network(r)
    bonds, motors = [c for c in ax.collections if isinstance(c, LineCollection)]
    segs = np.array(bonds.get_segments())
    a, c = r.bonds.T
    d = r.positions[c] - r.positions[a]
    d[:, 0] += r.bond_shift[:, 0] * r.Lx + r.bond_shift[:, 1] * r.gamma * r.Ly
    d[:, 1] += r.bond_shift[:, 1] * r.Ly
    first, extra = segs[:r.n_bonds], segs[r.n_bonds:]
    assert inside(r, first[:, 0]) and inside(r, extra[:, 1])
    assert np.allclose(first[:, 1] - first[:, 0], d, atol=1e-12)
    leaving = ~np.array([inside(r, p[None]) for p in first[:, 1]])
    assert 0 < len(extra) == leaving.sum()
    assert r.n_motors <= len(motors.get_segments()) <= 2 * r.n_motors
    with pytest.raises(ValueError, match="needs the non-affine field"):
        draw.network(r, field=True)
