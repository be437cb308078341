"""draw.py - a realization's network drawn with matplotlib, as `motornet draw` draws its SVG:
filaments coloured by piece, crosslinks as black dots, motors as red dumbbells (folded ones
filled), the sheared periodic box; with field=True the non-affine displacement of every
crosslink as an arrow (Fig. 7). Imports matplotlib only when called."""
import numpy as np

PALETTE = ["#4a6fa5", "#6b8e6b", "#8c6d9e", "#a5804a", "#5f9ea0", "#7d7d7d"]


def _wrap(r, xy):
    """Positions wrapped into the sheared box a = (Lx, 0), b = (gamma Ly, Ly)."""
    v = xy[:, 1] / r.Ly
    u = (xy[:, 0] - v * r.gamma * r.Ly) / r.Lx
    u, v = u - np.floor(u), v - np.floor(v)
    return np.column_stack([u * r.Lx + v * r.gamma * r.Ly, v * r.Ly])


def _segments(r, pairs, shifts):
    """Line segments of the node pairs in the minimum image: from the first node's wrapped
    position, and once more into the second's where the pair leaves the box (the box clips
    both)."""
    if len(pairs) == 0:
        return np.zeros((0, 2, 2)), np.zeros(0, int)
    a, c = pairs.T
    d = r.positions[c] - r.positions[a]
    d[:, 0] += shifts[:, 0] * r.Lx + shifts[:, 1] * r.gamma * r.Ly
    d[:, 1] += shifts[:, 1] * r.Ly
    wa, wc = _wrap(r, r.positions[a]), _wrap(r, r.positions[c])
    first = np.stack([wa, wa + d], axis=1)
    out = np.abs(wa + d - wc).max(axis=1) > 1e-6
    second = np.stack([wc[out] - d[out], wc[out]], axis=1)
    return np.concatenate([first, second]), np.concatenate([np.arange(len(a)),
                                                            np.flatnonzero(out)])


def network(r, ax=None, field=False, arrow_scale=None):
    """Draws the Result r (motornet.realize, Store.network) on ax (a new figure's axes when
    None) and returns ax. field: the non-affine field (measure nonaffine), each arrow
    arrow_scale x |dr_NA/dgamma| long (default: the longest 2 l0)."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon

    if ax is None:
        aspect = (r.Lx + abs(r.gamma) * r.Ly) / r.Ly
        ax = plt.figure(figsize=(6 * aspect, 6.4)).add_subplot()
    shear = r.gamma * r.Ly
    corners = np.array([[0, 0], [r.Lx, 0], [r.Lx + shear, r.Ly], [shear, r.Ly]])
    box = Polygon(corners, closed=True, fill=False, edgecolor="black", linewidth=1.2)
    ax.add_patch(box)
    fade = 0.35 if field else 1.0
    segs, which = _segments(r, r.bonds, r.bond_shift)
    colours = [PALETTE[abs(int(f)) % len(PALETTE)] for f in r.bond_filament[which]]
    width = 60 / max(r.Lx, r.Ly)
    ax.add_collection(LineCollection(segs, colors=colours, linewidths=width, alpha=fade,
                                     clip_path=box, capstyle="round"))
    xl = _wrap(r, r.positions[r.crosslink])
    ax.scatter(xl[:, 0], xl[:, 1], s=(0.6 if field else 1) * 3 * width ** 2, c="black",
               zorder=3, clip_path=box, alpha=fade)
    if len(r.motors):
        segs, _ = _segments(r, r.motors, r.motor_shift)
        ax.add_collection(LineCollection(segs, colors="#d01010", linewidths=1.8 * width,
                                         clip_path=box, zorder=4))
        ends = _wrap(r, r.positions[r.motors.reshape(-1)])
        ax.scatter(ends[:, 0], ends[:, 1], s=6 * width ** 2, c="#d01010", zorder=5,
                   clip_path=box)
    if field:
        if len(r.nonaffine) == 0:
            raise ValueError("field=True needs the non-affine field: realize with "
                             "measure=('linear', 'nonaffine'), or Store.network(id, field=True)")
        v = r.nonaffine
        mag = np.hypot(v[:, 2], v[:, 3])
        scale = arrow_scale or (2.0 / mag.max() if mag.max() > 0 else 1.0)
        at = _wrap(r, v[:, :2])
        ax.quiver(at[:, 0], at[:, 1], scale * v[:, 2], scale * v[:, 3], angles="xy",
                  scale_units="xy", scale=1, width=0.003, color="black", zorder=6)
    pad = 0.5
    ax.set_xlim(min(0, shear) - pad, r.Lx + max(0, shear) + pad)
    ax.set_ylim(-pad, r.Ly + pad)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title("W = %d, kappa = %g, rho_M = %g, f0 = %g, %s motors on %ss, seed %d\n"
                 "%d motors (red), folded fraction %.2f" % (
                     r.W, r.kappa, r.rho_m, r.f0, r.motor, r.motor_span, r.seed, r.n_motors,
                     r.folded_fraction), fontsize=9)
    return ax
