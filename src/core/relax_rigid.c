/* relax_rigid.c - a trust step's floppy piece turned as a rigid body (relax_impl.h).
 *
 * After the last fold of an active network most of trust's iterations walk one floppy piece
 * (two filament ends crosslinked side by side, hinged where they join the network) down a
 * weak negative curvature (docs/PERFORMANCE.md, "Why newton needs ~1000 iterations"). The
 * linear step moves its nodes along the tangents of their arcs about the hinge, which
 * stretches the piece by r phi^2 / 2 at radius r: energy the quadratic model does not
 * predict, so the gain ratio cuts the step to ~0.005 l0 and the swing takes hundreds of
 * iterations. When the step is that of a rigid rotation of a small piece, the trial point
 * turns the piece about its center of rotation by the step's angle instead: the same point to
 * first order, without the stretch. The piece is found from the step alone, through the
 * Hessian's pattern, so it needs nothing from the objective. */
#include <math.h>

#include "relax_impl.h"

/* A node belongs to the piece if its step is at least this share of the largest one. */
#define RIGID_STEP_SHARE 0.1
/* The largest residual of the rigid fit, relative to the piece's step (rms): a piece that
 * also deforms keeps the linear step. */
#define RIGID_FIT_TOL 0.05
/* The largest distance of a piece node, and of its center of rotation, from the piece's
 * middle: a floppy piece is a few bonds long and hinged at its end (at W = 64: 7-11 nodes
 * within 2 l0); one that wraps across the periodic box would have its nodes far apart, and a
 * step that mostly translates the piece (a far center) is turned exactly by the linear step. */
#define RIGID_EXTENT 4.0

/* The connected set (through H's pattern) of nodes around the node of the largest step whose
 * step is at least RIGID_STEP_SHARE of it, into rb->piece; 0 if it has more than
 * RELAX_RIGID_NODES nodes (the step is not concentrated on a piece) or fewer than 3. */
static int rigid_piece_grow(relax_rigid *rb, const relax_sparse *H, const double *v)
{
    const int nodes = H->n / 2;
    int kmax = 0;
    double vmax = 0;
    for (int k = 0; k < nodes; k++) {
        double s = hypot(v[2 * k], v[2 * k + 1]);
        if (s > vmax)
            vmax = s, kmax = k;
    }
    if (!(vmax > 0))
        return 0;
    int np = 0, fits = 1;
    rb->piece[np++] = kmax;
    rb->mark[kmax] = 1;
    for (int q = 0; q < np && fits; q++) {
        const int k = rb->piece[q];
        for (int e = H->row_ptr[2 * k]; e < H->row_ptr[2 * k + 1]; e++) {
            const int j = H->col[e] / 2;
            if (rb->mark[j] || hypot(v[2 * j], v[2 * j + 1]) < RIGID_STEP_SHARE * vmax)
                continue;
            if (np == RELAX_RIGID_NODES) {
                fits = 0;
                break;
            }
            rb->mark[j] = 1;
            rb->piece[np++] = j;
        }
    }
    for (int q = 0; q < np; q++)
        rb->mark[rb->piece[q]] = 0;
    return fits && np >= 3 ? np : 0;
}

/* Fits v = u + omega z x (x - xb) on the piece (least squares: u the mean step, xb the mean
 * position) and keeps the residual; 1 if the fit is within RIGID_FIT_TOL and the piece and
 * its center of rotation within RIGID_EXTENT, with the center in rb->center. */
static int rigid_piece_fit(relax_rigid *rb, const double *x, const double *v)
{
    const int np = rb->n_piece;
    double xb[2] = {0, 0}, u[2] = {0, 0};
    for (int q = 0; q < np; q++)
        for (int d = 0; d < 2; d++) {
            xb[d] += x[2 * rb->piece[q] + d] / np;
            u[d] += v[2 * rb->piece[q] + d] / np;
        }
    double num = 0, den = 0, vv = 0, extent = 0;
    for (int q = 0; q < np; q++) {
        const int k = rb->piece[q];
        const double rx = x[2 * k] - xb[0], ry = x[2 * k + 1] - xb[1];
        num += rx * (v[2 * k + 1] - u[1]) - ry * (v[2 * k] - u[0]);
        den += rx * rx + ry * ry;
        vv += v[2 * k] * v[2 * k] + v[2 * k + 1] * v[2 * k + 1];
        extent = fmax(extent, hypot(rx, ry));
    }
    const double w = den > 0 ? num / den : 0;
    if (!(hypot(u[0], u[1]) <= RIGID_EXTENT * fabs(w)) || extent > RIGID_EXTENT)
        return 0; /* w = 0 or NaN, or a center of rotation far from the piece */
    double res = 0;
    for (int q = 0; q < np; q++) {
        const int k = rb->piece[q];
        const double rx = x[2 * k] - xb[0], ry = x[2 * k + 1] - xb[1];
        double *e = rb->residual + 2 * q;
        e[0] = v[2 * k] - (u[0] - w * ry);
        e[1] = v[2 * k + 1] - (u[1] + w * rx);
        res += e[0] * e[0] + e[1] * e[1];
    }
    if (res > RIGID_FIT_TOL * RIGID_FIT_TOL * vv)
        return 0;
    rb->omega = w;
    rb->center[0] = xb[0] - u[1] / w; /* where u + w z x (c - xb) = 0 */
    rb->center[1] = xb[1] + u[0] / w;
    return 1;
}

int relax_rigid_find(relax_rigid *rb, const relax_sparse *H, const double *x, const double *v)
{
    rb->n_piece = rigid_piece_grow(rb, H, v);
    if (rb->n_piece && !rigid_piece_fit(rb, x, v))
        rb->n_piece = 0;
    return rb->n_piece > 0;
}

void relax_rigid_turn(const relax_rigid *rb, const double *x, double a, double *xt)
{
    const double c = cos(a * rb->omega), s = sin(a * rb->omega);
    for (int q = 0; q < rb->n_piece; q++) {
        const int k = rb->piece[q];
        const double rx = x[2 * k] - rb->center[0], ry = x[2 * k + 1] - rb->center[1];
        xt[2 * k] = rb->center[0] + c * rx - s * ry + a * rb->residual[2 * q];
        xt[2 * k + 1] = rb->center[1] + s * rx + c * ry + a * rb->residual[2 * q + 1];
    }
}
