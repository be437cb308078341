/* export_lammps.c - a network state as a LAMMPS data file plus an input script that evaluates
 * it (`motornet realize --export-lammps FILE`), the project's peer check against LAMMPS and
 * the way users take networks into LAMMPS and OVITO. docs/LAMMPS.md is the user's page.
 *
 * Mapping (docs/MODEL.md "Energy", "Motors"; mu = 1, s = l0/n_sub):
 *   stretch  mu/(2s) (|d| - l)^2      bond_style harmonic  K (r - r0)^2, K = mu/(2s), r0 = l
 *            bond type 1 = filament bonds (r0 = s); restlength motors: the bonds of the
 *            motor strands (one segment for the segment span) are type 2, same K,
 *            r0 = s - f0 s / mu.
 *   bend     (kappa/s)(1 - t1.t2)     angle_style cosine  K (1 + cos theta), K = kappa/s.
 *            LAMMPS's theta is the angle at the middle atom between the bonds to the outer
 *            atoms, so cos theta = (-d1).d2 / |d1||d2| = -t1.t2: the two forms are identical
 *            (straight filament: theta = 180 deg, E = 0). Angle atoms: a of b1, the shared
 *            node, c of b2.
 *   dipole   f0 sqrt(r^2 + eps^2)     one extra bond (type 2) per motor between its two
 *            crosslinks (the ends of its strand, m segments apart), bond_style table (through
 * bond_style hybrid). No bond style of the LAMMPS build in Debian (29 Sep 2021: class2 fene
 * fene/expand gromos harmonic hybrid morse quartic special table zero) expresses sqrt(r^2 + eps^2)
 * exactly, so it is tabulated: the table's knots r_i = i h, h = 2^-16 l0 (exact binary fractions),
 * are exactly the knots of LAMMPS's internal table (bond_style table spline N with the file's N),
 * so the internal table holds the exact values and the only error is LAMMPS's runtime cubic spline
 * between knots, which scales as h^4 f0 / eps^3: measured (tests/test_lammps.c) 1.1e-10 f0 in the
 *            energy and 3e-11 f0 in A sigma at a folded motor (r ~ eps), ~1e-16 f0 for an
 *            open one (r > 1e-3 l0), i.e. round-off. At r = 0 exactly LAMMPS's bond force
 *            F(r)/r is 0/0 (NaN stress) where motornet's is finite. The motor's r is the
 *            minimum image of r_j - r_i, which equals motornet's sum of the strand's bond
 *            vectors while that is shorter than half the box (checked: a longer strand
 *            cannot be exported).
 *   no pair forces: pair_style zero; the ghost cutoff (comm_modify cutoff) covers the
 *   longest bond so that LAMMPS finds every bond partner's closest image.
 *
 * Stress. LAMMPS's pressure tensor at T = 0 is P_ab = W_ab / V with the virial
 * W_ab = sum over bonds (x_1 - x_2)_a (x_1 - x_2)_b F(r)/r (F = -dE/dr, the pair force
 * along the bond; angles likewise sum relative position times force). For a term E(d),
 * W_xy = -sum (dE/dd)_x d_y. In 2D (dimension 2) LAMMPS's "volume" is the area
 * V = xprd * yprd = Lx * Ly = A (compute pressure), so
 *     sigma = (1/A) sum (dE/dd)_x d_y = -pxy,
 * with the same area A, at any state (not only at equilibrium); checked numerically in
 * tests/test_lammps.c to ~1e-14. Energy: LAMMPS lj units normalise thermo output per atom
 * by default (thermo_modify norm yes), so the input sets `thermo_modify norm no`, and then
 * pe = motornet's total energy.
 *
 * Box and images. The data file's box is xlo 0 xhi Lx, ylo 0 yhi Ly, zlo -0.5 zhi 0.5, tilt
 * xy = gamma Ly (then LAMMPS's periodic images r + i (Lx, 0) + j (xy, Ly) are exactly
 * motornet's Lees-Edwards images). LAMMPS refuses |xy| > Lx/2; a lattice of images is the
 * same with b = (xy, Ly) replaced by b - k (Lx, 0), so a larger tilt is reduced by a whole
 * number of Lx (the state and every energy are unchanged; bond x-shifts become nx + k ny).
 * Positions are wrapped into the box and each atom gets image flags such that, over a
 * spanning forest of the bonds (breadth first, integers only), every bond of the forest is
 * the plain difference of unwrapped positions; a bond that closes a loop winding around
 * the periodic box cannot be made so, by topology. LAMMPS itself ignores image flags for
 * bonds (closest image), so they only matter for unwrapped output (dumps, OVITO).
 */
#include "export.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "net.h"

#define TABLE_H_LOG2 16            /* table spacing h = 2^-16 (in l0) */
#define TABLE_MAX_POINTS (1 << 22) /* refuse absurd tables (motors stretched > 40 l0) */

char *export_lammps_input_path(const char *path, char *buf, size_t buflen)
{
    int k = snprintf(buf, buflen, "%s.in", path);
    return (k < 0 || (size_t)k >= buflen) ? NULL : buf;
}

/* Geometry of the exported box: lattice vectors a = (Lx, 0), b = (xy, Ly) with xy reduced,
 * and k with gamma Ly = xy + k Lx. */
typedef struct {
    double Lx, Ly, xy, shear_x; /* shear_x = gamma Ly, motornet's unreduced tilt */
    long k;
} box;

/* 1 if (dx, dy) is the shortest of its periodic images (what LAMMPS's closest image uses). */
static int is_min_image(const box *bx, double dx, double dy)
{
    double r2 = dx * dx + dy * dy;
    for (int j = -1; j <= 1; j++)
        for (int i = -2; i <= 2; i++) {
            if (!i && !j)
                continue;
            double ex = dx + i * bx->Lx + j * bx->xy, ey = dy + j * bx->Ly;
            if (ex * ex + ey * ey < r2 * (1 - 1e-12))
                return 0;
        }
    return 1;
}

/* Wraps (x, y) into the triclinic box: x = w + ix a + iy b with w inside. */
static void wrap(const box *bx, double x, double y, double *wx, double *wy, long *ix, long *iy)
{
    double fy = floor(y / bx->Ly);
    y -= fy * bx->Ly;
    x -= fy * bx->xy;
    if (y >= bx->Ly) { /* rounding at the upper edge */
        y -= bx->Ly;
        x -= bx->xy;
        fy += 1;
    } else if (y < 0) {
        y += bx->Ly;
        x += bx->xy;
        fy -= 1;
    }
    double sx = x - bx->xy * (y / bx->Ly);
    double fx = floor(sx / bx->Lx);
    x -= fx * bx->Lx;
    sx -= fx * bx->Lx;
    if (sx >= bx->Lx) {
        x -= bx->Lx;
        fx += 1;
    } else if (sx < 0) {
        x += bx->Lx;
        fx -= 1;
    }
    *wx = x;
    *wy = y;
    *ix = (long)fx;
    *iy = (long)fy;
}

/* Image offsets img (2 per node, integers) with u_i = pos_i + img_i . (a, b): breadth first
 * over the bonds, u_c = u_a + d across every tree bond. Returns 0, -1 on allocation failure. */
static int unwrap_images(const net *n, const int *bnx, long *img)
{
    const int N = n->n_nodes, B = n->n_bonds;
    int *deg = calloc((size_t)N + 1, sizeof(int));
    int *adj = malloc(sizeof(int) * 2 * (size_t)(B > 0 ? B : 1));
    int *queue = malloc(sizeof(int) * (size_t)N);
    unsigned char *seen = calloc((size_t)N, 1);
    if (!deg || !adj || !queue || !seen) {
        free(deg);
        free(adj);
        free(queue);
        free(seen);
        return -1;
    }
    for (int b = 0; b < B; b++) {
        deg[n->bond_a[b] + 1]++;
        deg[n->bond_c[b] + 1]++;
    }
    for (int i = 0; i < N; i++)
        deg[i + 1] += deg[i];
    int *fill = queue; /* reuse as a cursor array before the walk */
    for (int i = 0; i < N; i++)
        fill[i] = deg[i];
    for (int b = 0; b < B; b++) {
        adj[fill[n->bond_a[b]]++] = b;
        adj[fill[n->bond_c[b]]++] = b;
    }
    for (int root = 0; root < N; root++) {
        if (seen[root])
            continue;
        int head = 0, tail = 0;
        queue[tail++] = root;
        seen[root] = 1;
        img[2 * root] = img[2 * root + 1] = 0;
        while (head < tail) {
            int p = queue[head++];
            for (int e = deg[p]; e < deg[p + 1]; e++) {
                int b = adj[e], a = n->bond_a[b], c = n->bond_c[b];
                int q = a == p ? c : a;
                if (seen[q])
                    continue;
                /* u_c - u_a = pos_c - pos_a + (img_c - img_a).(a, b) must be d:
                 * img_c = img_a + (nx', ny). */
                long sx = bnx[b], sy = n->bond_ny[b];
                if (q == c) {
                    img[2 * q] = img[2 * p] + sx;
                    img[2 * q + 1] = img[2 * p + 1] + sy;
                } else {
                    img[2 * q] = img[2 * p] - sx;
                    img[2 * q + 1] = img[2 * p + 1] - sy;
                }
                seen[q] = 1;
                queue[tail++] = q;
            }
        }
    }
    free(deg);
    free(adj);
    free(queue);
    free(seen);
    return 0;
}

/* Closes f, turning any write error into a message naming path. */
static int close_checked(FILE *f, const char *path, char *err, size_t errlen)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return err_set(err, errlen, "export_lammps: error writing '%s' (disk full or I/O error)",
                       path);
    return 0;
}

static int write_table(const net *n, const char *path, double rmax, int *npoints, char *err,
                       size_t errlen)
{
    const double h = ldexp(1.0, -TABLE_H_LOG2);
    double seg = n->n_sub * n->s;
    double hi = 2 * seg > 1.5 * rmax ? 2 * seg : 1.5 * rmax;
    double cells = ceil(hi / h);
    if (!(cells < TABLE_MAX_POINTS))
        return err_set(err, errlen, "export_lammps: '%s': a motor is too long to tabulate", path);
    int N = (int)cells + 1;
    FILE *f = fopen(path, "w");
    if (!f)
        return err_set(err, errlen, "export_lammps: cannot write '%s': %s", path, strerror(errno));
    const double f0 = n->f0, eps = n->motor_eps;
    fprintf(f,
            "# motornet dipole motor bond: E = f0 sqrt(r^2 + eps^2), f0 = %.17g, "
            "eps = %.17g\n# columns: index r E F = -dE/dr; knots r = i * 2^-%d\n\n",
            f0, eps, TABLE_H_LOG2);
    /* FP: dF/dr at both ends, F' = -f0 eps^2 / (r^2 + eps^2)^(3/2). */
    double rh = (N - 1) * h;
    if (eps > 0) {
        double flo = -f0 / eps, rho = sqrt(rh * rh + eps * eps);
        double fhi = -f0 * eps * eps / (rho * rho * rho);
        fprintf(f, "MOTOR\nN %d FP %.17g %.17g\n\n", N, flo, fhi);
    } else {
        fprintf(f, "MOTOR\nN %d\n\n", N);
    }
    for (int i = 0; i < N; i++) {
        double r = i * h, rho = sqrt(r * r + eps * eps);
        double e = f0 * rho, F = rho > 0 ? -f0 * r / rho : -f0;
        fprintf(f, "%d %.17g %.17g %.17g\n", i + 1, r, e, F);
    }
    *npoints = N;
    return close_checked(f, path, err, errlen);
}

/* What the exported files need, computed once from the network and state: the box, bond
 * types and their rest lengths, x-shifts in the reduced box, image flags, longest bond and
 * longest motor. */
typedef struct {
    box bx;
    double gamma;
    int dipole, restlen, nbondtypes;
    long nb_total;
    int *btype, *bnx;
    long *img;
    double rest[3], maxlen, rmax;
} export_plan;

static void plan_free(export_plan *pl)
{
    free(pl->btype);
    free(pl->bnx);
    free(pl->img);
}

/* Sets motor strands' bonds to type 2 (restlength) and checks dipole motors' ends. */
static int plan_motors(const net *n, const double *pos, export_plan *pl, char *msg, size_t len)
{
    for (int m = 0; m < n->n_motors; m++) {
        int k = n->motor_strand[m];
        if (k < 0 || k >= n->n_strands) {
            snprintf(msg, len, "motor %d has no strand (net_strands_find, net_motor_place)", m);
            return -1;
        }
        double rx = 0, ry = 0, ex, ey;
        for (int q = n->strand_ptr[k]; q < n->strand_ptr[k + 1]; q++) {
            int b = n->strand_bonds[q];
            double dx, dy;
            if (pl->restlen)
                pl->btype[b] = 2;
            net_image_vector(n, pos, pl->gamma, n->bond_a[b], n->bond_c[b], n->bond_nx[b],
                             n->bond_ny[b], &dx, &dy);
            rx += dx;
            ry += dy;
        }
        if (!pl->dipole)
            continue;
        /* The bond i -> j must be the strand's summed bond vector. */
        net_image_vector(n, pos, pl->gamma, n->motor_i[m], n->motor_j[m], n->motor_nx[m],
                         n->motor_ny[m], &ex, &ey);
        double r = hypot(rx, ry), tol = 1e-9 * n->n_sub * n->s * n->motor_len[m];
        if (!(hypot(ex - rx, ey - ry) <= tol || hypot(ex + rx, ey + ry) <= tol)) {
            snprintf(msg, len,
                     "motor %d: nodes %d -> %d with shift (%d, %d) are not the ends of "
                     "its strand",
                     m, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m]);
            return -1;
        }
        if (!is_min_image(&pl->bx, rx, ry)) {
            snprintf(msg, len,
                     "motor %d (length %.6g, %d segments) is not the shortest of its periodic "
                     "images, which LAMMPS would use instead",
                     m, r, n->motor_len[m]);
            return -1;
        }
        if (r > pl->rmax)
            pl->rmax = r;
    }
    return 0;
}

/* Bond types, one rest length per type, minimum images, reduced shifts, image flags. */
static int plan_make(const net *n, const double *pos, double gamma, export_plan *pl, char *msg,
                     size_t len)
{
    memset(pl, 0, sizeof *pl);
    pl->gamma = gamma;
    pl->dipole = n->motor == MOTOR_DIPOLE && n->n_motors > 0;
    pl->restlen = n->motor == MOTOR_RESTLENGTH && n->n_motors > 0;
    box *bx = &pl->bx;
    bx->Lx = n->Lx;
    bx->Ly = n->Ly;
    bx->shear_x = gamma * n->Ly;
    bx->k = 0;
    if (fabs(bx->shear_x) > 0.5 * bx->Lx)
        bx->k = (long)floor(bx->shear_x / bx->Lx + 0.5);
    bx->xy = bx->shear_x - bx->k * bx->Lx;

    const int B = n->n_bonds;
    pl->btype = malloc(sizeof(int) * (size_t)(B > 0 ? B : 1));
    pl->bnx = malloc(sizeof(int) * (size_t)(B > 0 ? B : 1));
    pl->img = malloc(sizeof(long) * 2 * (size_t)n->n_nodes);
    if (!pl->btype || !pl->bnx || !pl->img) {
        snprintf(msg, len, "out of memory");
        return -1;
    }
    for (int b = 0; b < B; b++)
        pl->btype[b] = 1;
    if (plan_motors(n, pos, pl, msg, len) != 0)
        return -1;
    pl->rest[0] = pl->rest[1] = pl->rest[2] = NAN;
    for (int b = 0; b < B; b++) {
        int t = pl->btype[b];
        if (isnan(pl->rest[t]))
            pl->rest[t] = n->bond_rest[b];
        else if (n->bond_rest[b] != pl->rest[t]) {
            snprintf(msg, len,
                     "bond %d has rest length %.17g, not %.17g as the other type-%d bonds "
                     "(LAMMPS gets one rest length per bond type)",
                     b, n->bond_rest[b], pl->rest[t], t);
            return -1;
        }
        double dx, dy;
        net_image_vector(n, pos, gamma, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b],
                         &dx, &dy);
        double blen = hypot(dx, dy);
        if (!is_min_image(bx, dx, dy)) {
            snprintf(msg, len,
                     "bond %d (length %.6g) is not the shortest of its periodic images, which "
                     "LAMMPS would use instead",
                     b, blen);
            return -1;
        }
        if (blen > pl->maxlen)
            pl->maxlen = blen;
        pl->bnx[b] = (int)(n->bond_nx[b] + bx->k * n->bond_ny[b]);
    }
    if (pl->maxlen < pl->rmax)
        pl->maxlen = pl->rmax;
    if (unwrap_images(n, pl->bnx, pl->img) < 0) {
        snprintf(msg, len, "out of memory");
        return -1;
    }
    pl->nbondtypes = (pl->dipole || pl->restlen) ? 2 : 1;
    pl->nb_total = B + (pl->dipole ? n->n_motors : 0);
    return 0;
}

/* (a) The data file: box, atoms with image flags, bonds (motor bonds last), angles. */
static int write_data(const net *n, const double *pos, const export_plan *pl, const char *path,
                      char *err, size_t errlen)
{
    const box *bx = &pl->bx;
    const int B = n->n_bonds, M = n->n_motors;
    FILE *f = fopen(path, "w");
    if (!f)
        return err_set(err, errlen, "export_lammps: cannot write '%s': %s", path, strerror(errno));
    fprintf(f,
            "LAMMPS data file from motornet (W %d, n_sub %d, gamma %.17g, motors %d %s; "
            "see docs/LAMMPS.md)\n\n",
            n->W, n->n_sub, pl->gamma, M, n->motor == MOTOR_DIPOLE ? "dipole" : "restlength");
    fprintf(f, "%d atoms\n1 atom types\n%ld bonds\n%d bond types\n%d angles\n1 angle types\n\n",
            n->n_nodes, pl->nb_total, pl->nbondtypes, n->n_tri);
    fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n%.17g 0 0 xy xz yz\n\n", bx->Lx,
            bx->Ly, bx->xy);
    fprintf(f, "Atoms # angle\n\n");
    for (int i = 0; i < n->n_nodes; i++) {
        double wx, wy;
        long ix, iy;
        wrap(bx, pos[2 * i], pos[2 * i + 1], &wx, &wy, &ix, &iy);
        int mol = n->node_fil ? n->node_fil[i] + 1 : 1;
        fprintf(f, "%d %d 1 %.17g %.17g 0 %ld %ld 0\n", i + 1, mol, wx, wy, ix + pl->img[2 * i],
                iy + pl->img[2 * i + 1]);
    }
    if (pl->nb_total > 0) {
        fprintf(f, "\nBonds\n\n");
        for (int b = 0; b < B; b++)
            fprintf(f, "%d %d %d %d\n", b + 1, pl->btype[b], n->bond_a[b] + 1, n->bond_c[b] + 1);
        if (pl->dipole)
            for (int m = 0; m < M; m++)
                fprintf(f, "%d 2 %d %d\n", B + m + 1, n->motor_i[m] + 1, n->motor_j[m] + 1);
    }
    if (n->n_tri > 0) {
        fprintf(f, "\nAngles\n\n");
        for (int t = 0; t < n->n_tri; t++) {
            int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
            fprintf(f, "%d 1 %d %d %d\n", t + 1, n->bond_a[b1] + 1, n->bond_c[b1] + 1,
                    n->bond_c[b2] + 1);
        }
    }
    return close_checked(f, path, err, errlen);
}

/* (b) The input script that reads the data (and table) and prints pe and pxy. */
static int write_input(const net *n, const export_plan *pl, const char *path, const char *inpath,
                       const char *tabpath, int npoints, char *err, size_t errlen)
{
    FILE *f = fopen(inpath, "w");
    if (!f)
        return err_set(err, errlen, "export_lammps: cannot write '%s': %s", inpath,
                       strerror(errno));
    const double K = n->mu / (2 * n->s), Ka = n->kappa / n->s;
    /* Ghost atoms out to past the longest bond (LAMMPS finds bond partners by their closest
     * image among owned and ghost atoms); generous, and cheap without pair forces. */
    double seg = n->n_sub * n->s, cut = 1.5 * pl->maxlen > 2 * seg ? 1.5 * pl->maxlen : 2 * seg;
    fprintf(f,
            "# LAMMPS input written by motornet (docs/LAMMPS.md): evaluates the exported state.\n"
            "# pe = motornet's energy (thermo_modify norm no), pxy = -sigma (2D: area Lx Ly).\n"
            "# Paths are as given to motornet; override with -var data FILE [-var table "
            "FILE.table].\n"
            "units           lj\n"
            "dimension       2\n"
            "boundary        p p p\n"
            "atom_style      angle\n"
            "variable        data index %s\n",
            path);
    if (pl->dipole)
        fprintf(f, "variable        table index %s\n", tabpath);
    fprintf(f,
            "read_data       ${data}\n"
            "mass            * 1.0\n"
            "pair_style      zero %.17g\n"
            "pair_coeff      * *\n"
            "comm_modify     cutoff %.17g\n",
            0.1 * seg, cut);
    double r1 = isnan(pl->rest[1]) ? n->s : pl->rest[1];
    if (pl->dipole) {
        fprintf(f,
                "bond_style      hybrid harmonic table spline %d\n"
                "bond_coeff      1 harmonic %.17g %.17g\n"
                "bond_coeff      2 table ${table} MOTOR\n",
                npoints, K, r1);
    } else {
        fprintf(f, "bond_style      harmonic\nbond_coeff      1 %.17g %.17g\n", K, r1);
        if (pl->restlen)
            fprintf(f, "bond_coeff      2 %.17g %.17g\n", K, pl->rest[2]);
    }
    fprintf(f,
            "angle_style     cosine\n"
            "angle_coeff     1 %.17g\n"
            "thermo_style    custom step pe pxy\n"
            "thermo_modify   norm no format float %%.17g\n"
            "run             0\n"
            "print           \"MOTORNET_LAMMPS pe $(pe:%%.17g) pxy $(pxy:%%.17g)\"\n",
            Ka);
    return close_checked(f, inpath, err, errlen);
}

int export_lammps(const net *n, const double *pos, double gamma, const char *path, char *err,
                  size_t errlen)
{
    if (!n || !pos || !path || !*path)
        return err_set(err, errlen, "export_lammps: no network, state or path");
    if (strpbrk(path, " \t\n\r\"'$#&;|<>`\\"))
        return err_set(err, errlen,
                       "export_lammps: '%s': the path must not contain blanks, quotes or any "
                       "of $#&;|<>`\\ (LAMMPS input syntax)",
                       path);
    if (!isfinite(gamma))
        return err_set(err, errlen, "export_lammps: '%s': gamma is not finite", path);
    if (!(n->Lx > 0 && n->Ly > 0 && isfinite(n->Lx) && isfinite(n->Ly) && n->s > 0 &&
          n->n_sub >= 1 && n->n_nodes > 0))
        return err_set(err, errlen,
                       "export_lammps: '%s': the network has no valid box, s or "
                       "nodes",
                       path);
    for (int i = 0; i < 2 * n->n_nodes; i++)
        if (!isfinite(pos[i]))
            return err_set(err, errlen, "export_lammps: '%s': node positions are not finite", path);
    char inpath[4096], tabpath[4096];
    if (!export_lammps_input_path(path, inpath, sizeof inpath) ||
        snprintf(tabpath, sizeof tabpath, "%s.table", path) >= (int)sizeof tabpath)
        return err_set(err, errlen, "export_lammps: '%s': path too long", path);

    export_plan pl;
    char msg[200];
    int rc = -1, npoints = 0;
    if (plan_make(n, pos, gamma, &pl, msg, sizeof msg) != 0)
        err_set(err, errlen, "export_lammps: '%s': %s", path, msg);
    else if (write_data(n, pos, &pl, path, err, errlen) == 0 &&
             (!pl.dipole || write_table(n, tabpath, pl.rmax, &npoints, err, errlen) == 0))
        rc = write_input(n, &pl, path, inpath, tabpath, npoints, err, errlen);
    plan_free(&pl);
    return rc;
}

int export_lammps_realization(const net_params *p, double gamma, double perturb, const char *path,
                              char *err, size_t errlen)
{
    net *n = net_build(p, err, errlen);
    if (!n)
        return -1;
    double *pos = malloc(sizeof(double) * 2 * (size_t)n->n_nodes);
    if (!pos) {
        net_free(n);
        return err_set(err, errlen, "export_lammps: '%s': out of memory", path);
    }
    net_initial_state(n, gamma, perturb, pos);
    int rc = export_lammps(n, pos, gamma, path, err, errlen);
    free(pos);
    net_free(n);
    return rc;
}
