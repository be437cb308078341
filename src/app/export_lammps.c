/* export_lammps.c - a network state as a LAMMPS data file plus an input script that evaluates
 * it (`motornet realize --export-lammps FILE`), the project's peer check against LAMMPS and
 * the way users take networks into LAMMPS and OVITO. docs/LAMMPS.md is the user's page.
 *
 * Mapping (MODEL.md "Energy", "Motors"; mu = 1, s = l0/n_sub):
 *   stretch  mu/(2s) (|d| - l)^2      bond_style harmonic  K (r - r0)^2, K = mu/(2s), r0 = l
 *            bond type 1 = filament bonds (r0 = s); restlength motors: the motor segments'
 *            bonds are type 2, same K, r0 = s - delta/n_sub.
 *   bend     (kappa/s)(1 - t1.t2)     angle_style cosine  K (1 + cos theta), K = kappa/s.
 *            LAMMPS's theta is the angle at the middle atom between the bonds to the outer
 *            atoms, so cos theta = (-d1).d2 / |d1||d2| = -t1.t2: the two forms are identical
 *            (straight filament: theta = 180 deg, E = 0). Angle atoms: a of b1, the shared
 *            node, c of b2.
 *   dipole   f0 sqrt(r^2 + eps^2)     one extra bond (type 2) per motor between its two
 *            crosslinks, bond_style table (through bond_style hybrid). No bond style of the
 *            LAMMPS build in Debian (29 Sep 2021: class2 fene fene/expand gromos harmonic
 *            hybrid morse quartic special table zero) expresses sqrt(r^2 + eps^2) exactly, so
 *            it is tabulated: the table's knots r_i = i h, h = 2^-16 l0 (exact binary
 *            fractions), are exactly the knots of LAMMPS's internal table (bond_style table
 *            spline N with the file's N), so the internal table holds the exact values and
 *            the only error is LAMMPS's runtime cubic spline between knots, which
 *            scales as h^4 f0 / eps^3: measured (tests/test_lammps.c) 1.1e-10 f0 in the
 *            energy and 3e-11 f0 in A sigma at a folded motor (r ~ eps), ~1e-16 f0 for an
 *            open one (r > 1e-3 l0), i.e. round-off. At r = 0 exactly LAMMPS's bond force
 *            F(r)/r is 0/0 (NaN stress) where motornet's is finite. The motor's r is the
 *            minimum image of r_j - r_i, which equals motornet's sum of the segment's bond
 *            vectors.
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

#include "net.h"

#define TABLE_H_LOG2 16            /* table spacing h = 2^-16 (in l0) */
#define TABLE_MAX_POINTS (1 << 22) /* refuse absurd tables (motors stretched > 40 l0) */

static int fail(char *err, size_t errlen, const char *fmt, const char *a, const char *b)
{
    if (err && errlen)
        snprintf(err, errlen, fmt, a ? a : "", b ? b : "");
    return -1;
}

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

/* Motornet's bond vector r_c - r_a + nx (Lx, 0) + ny (gamma Ly, Ly). */
static void vec(const box *bx, const double *pos, int a, int c, int nx, int ny, double *dx,
                double *dy)
{
    *dx = pos[2 * c] - pos[2 * a] + nx * bx->Lx + ny * bx->shear_x;
    *dy = pos[2 * c + 1] - pos[2 * a + 1] + ny * bx->Ly;
}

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
        return fail(err, errlen, "export_lammps: error writing '%s'%s", path,
                    " (disk full or I/O error)");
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
        return fail(err, errlen, "export_lammps: '%s': a motor is too long to tabulate%s", path,
                    "");
    int N = (int)cells + 1;
    FILE *f = fopen(path, "w");
    if (!f)
        return fail(err, errlen, "export_lammps: cannot write '%s': %s", path, strerror(errno));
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

int export_lammps(const net *n, const double *pos, double gamma, const char *path, char *err,
                  size_t errlen)
{
    if (!n || !pos || !path || !*path)
        return fail(err, errlen, "export_lammps: %s%s", "no network, state or path", "");
    if (strpbrk(path, " \t\n\r\"'$#&;|<>`\\"))
        return fail(err, errlen,
                    "export_lammps: '%s': the path must not contain blanks, quotes or any "
                    "of $#&;|<>`\\ (LAMMPS input syntax)%s",
                    path, "");
    if (!isfinite(gamma))
        return fail(err, errlen, "export_lammps: '%s': gamma is not finite%s", path, "");
    if (!(n->Lx > 0 && n->Ly > 0 && isfinite(n->Lx) && isfinite(n->Ly) && n->s > 0 &&
          n->n_sub >= 1 && n->n_nodes > 0))
        return fail(err, errlen,
                    "export_lammps: '%s': the network has no valid box, s or "
                    "nodes%s",
                    path, "");
    for (int i = 0; i < 2 * n->n_nodes; i++)
        if (!isfinite(pos[i]))
            return fail(err, errlen, "export_lammps: '%s': node positions are not finite%s", path,
                        "");
    const int dipole = n->motor == MOTOR_DIPOLE && n->n_motors > 0;
    const int restlen = n->motor == MOTOR_RESTLENGTH && n->n_motors > 0;

    char inpath[4096], tabpath[4096];
    if (!export_lammps_input_path(path, inpath, sizeof inpath) ||
        snprintf(tabpath, sizeof tabpath, "%s.table", path) >= (int)sizeof tabpath)
        return fail(err, errlen, "export_lammps: '%s': path too long%s", path, "");

    box bx;
    bx.Lx = n->Lx;
    bx.Ly = n->Ly;
    bx.shear_x = gamma * n->Ly;
    bx.k = 0;
    if (fabs(bx.shear_x) > 0.5 * bx.Lx)
        bx.k = (long)floor(bx.shear_x / bx.Lx + 0.5);
    bx.xy = bx.shear_x - bx.k * bx.Lx;

    const int B = n->n_bonds, M = n->n_motors;
    int *btype = malloc(sizeof(int) * (size_t)(B > 0 ? B : 1));
    int *bnx = malloc(sizeof(int) * (size_t)(B > 0 ? B : 1));
    long *img = malloc(sizeof(long) * 2 * (size_t)n->n_nodes);
    if (!btype || !bnx || !img) {
        free(btype);
        free(bnx);
        free(img);
        return fail(err, errlen, "export_lammps: '%s': out of memory%s", path, "");
    }
    int rc = -1;
    char msg[160];
    FILE *f = NULL;

    /* Bond types, and the restlength of each type (uniform within a type). */
    for (int b = 0; b < B; b++)
        btype[b] = 1;
    for (int m = 0; m < M; m++) {
        int b0 = n->motor_bond0[m];
        if (b0 < 0 || b0 + n->n_sub > B) {
            snprintf(msg, sizeof msg, "motor %d has bonds out of range", m);
            fail(err, errlen, "export_lammps: '%s': %s", path, msg);
            goto out;
        }
        if (restlen)
            for (int q = 0; q < n->n_sub; q++)
                btype[b0 + q] = 2;
    }
    double rest[3] = {NAN, NAN, NAN};
    double maxlen = 0;
    for (int b = 0; b < B; b++) {
        int t = btype[b];
        if (isnan(rest[t]))
            rest[t] = n->bond_rest[b];
        else if (n->bond_rest[b] != rest[t]) {
            snprintf(msg, sizeof msg,
                     "bond %d has rest length %.17g, not %.17g as the other type-%d bonds "
                     "(LAMMPS gets one rest length per bond type)",
                     b, n->bond_rest[b], rest[t], t);
            fail(err, errlen, "export_lammps: '%s': %s", path, msg);
            goto out;
        }
        double dx, dy;
        vec(&bx, pos, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b], &dx, &dy);
        double len = hypot(dx, dy);
        if (!is_min_image(&bx, dx, dy)) {
            snprintf(msg, sizeof msg,
                     "bond %d (length %.6g) is not the shortest of its periodic images, which "
                     "LAMMPS would use instead",
                     b, len);
            fail(err, errlen, "export_lammps: '%s': %s", path, msg);
            goto out;
        }
        if (len > maxlen)
            maxlen = len;
        bnx[b] = (int)(n->bond_nx[b] + bx.k * n->bond_ny[b]);
    }
    /* Dipole motors: the bond i -> j must be the segment's summed bond vector. */
    double rmax = 0;
    if (dipole)
        for (int m = 0; m < M; m++) {
            double rx = 0, ry = 0, ex, ey;
            for (int q = 0; q < n->n_sub; q++) {
                int b = n->motor_bond0[m] + q;
                double dx, dy;
                vec(&bx, pos, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b], &dx, &dy);
                rx += dx;
                ry += dy;
            }
            vec(&bx, pos, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m], &ex, &ey);
            double r = hypot(rx, ry);
            double tol = 1e-9 * n->n_sub * n->s;
            if (!(hypot(ex - rx, ey - ry) <= tol || hypot(ex + rx, ey + ry) <= tol)) {
                snprintf(msg, sizeof msg,
                         "motor %d: nodes %d -> %d with shift (%d, %d) are not the ends of "
                         "its segment",
                         m, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m]);
                fail(err, errlen, "export_lammps: '%s': %s", path, msg);
                goto out;
            }
            if (!is_min_image(&bx, rx, ry)) {
                snprintf(msg, sizeof msg,
                         "motor %d (length %.6g) is not the shortest of its periodic images", m, r);
                fail(err, errlen, "export_lammps: '%s': %s", path, msg);
                goto out;
            }
            if (r > rmax)
                rmax = r;
        }
    if (maxlen < rmax)
        maxlen = rmax;
    if (unwrap_images(n, bnx, img) < 0) {
        fail(err, errlen, "export_lammps: '%s': out of memory%s", path, "");
        goto out;
    }

    int nbondtypes = (dipole || restlen) ? 2 : 1;
    long nb_total = B + (dipole ? M : 0);

    /* (a) the data file */
    f = fopen(path, "w");
    if (!f) {
        fail(err, errlen, "export_lammps: cannot write '%s': %s", path, strerror(errno));
        goto out;
    }
    fprintf(f,
            "LAMMPS data file from motornet (W %d, n_sub %d, gamma %.17g, motors %d %s; "
            "see docs/LAMMPS.md)\n\n",
            n->W, n->n_sub, gamma, M, n->motor == MOTOR_DIPOLE ? "dipole" : "restlength");
    fprintf(f, "%d atoms\n1 atom types\n%ld bonds\n%d bond types\n%d angles\n1 angle types\n\n",
            n->n_nodes, nb_total, nbondtypes, n->n_tri);
    fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n%.17g 0 0 xy xz yz\n\n", bx.Lx,
            bx.Ly, bx.xy);
    fprintf(f, "Atoms # angle\n\n");
    for (int i = 0; i < n->n_nodes; i++) {
        double wx, wy;
        long ix, iy;
        wrap(&bx, pos[2 * i], pos[2 * i + 1], &wx, &wy, &ix, &iy);
        int mol = n->node_fil ? n->node_fil[i] + 1 : 1;
        fprintf(f, "%d %d 1 %.17g %.17g 0 %ld %ld 0\n", i + 1, mol, wx, wy, ix + img[2 * i],
                iy + img[2 * i + 1]);
    }
    if (nb_total > 0) {
        fprintf(f, "\nBonds\n\n");
        for (int b = 0; b < B; b++)
            fprintf(f, "%d %d %d %d\n", b + 1, btype[b], n->bond_a[b] + 1, n->bond_c[b] + 1);
        if (dipole)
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
    rc = close_checked(f, path, err, errlen);
    f = NULL;
    if (rc < 0)
        goto out;
    rc = -1;

    /* (c) the motor table */
    int npoints = 0;
    if (dipole && write_table(n, tabpath, rmax, &npoints, err, errlen) < 0)
        goto out;

    /* (b) the input script */
    f = fopen(inpath, "w");
    if (!f) {
        fail(err, errlen, "export_lammps: cannot write '%s': %s", inpath, strerror(errno));
        goto out;
    }
    const double K = n->mu / (2 * n->s), Ka = n->kappa / n->s;
    /* Ghost atoms out to past the longest bond (LAMMPS finds bond partners by their closest
     * image among owned and ghost atoms); generous, and cheap without pair forces. */
    double seg = n->n_sub * n->s, cut = 1.5 * maxlen > 2 * seg ? 1.5 * maxlen : 2 * seg;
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
    if (dipole)
        fprintf(f, "variable        table index %s\n", tabpath);
    fprintf(f,
            "read_data       ${data}\n"
            "mass            * 1.0\n"
            "pair_style      zero %.17g\n"
            "pair_coeff      * *\n"
            "comm_modify     cutoff %.17g\n",
            0.1 * seg, cut);
    double r1 = isnan(rest[1]) ? n->s : rest[1];
    if (dipole) {
        fprintf(f,
                "bond_style      hybrid harmonic table spline %d\n"
                "bond_coeff      1 harmonic %.17g %.17g\n"
                "bond_coeff      2 table ${table} MOTOR\n",
                npoints, K, r1);
    } else {
        fprintf(f, "bond_style      harmonic\nbond_coeff      1 %.17g %.17g\n", K, r1);
        if (restlen)
            fprintf(f, "bond_coeff      2 %.17g %.17g\n", K, rest[2]);
    }
    fprintf(f,
            "angle_style     cosine\n"
            "angle_coeff     1 %.17g\n"
            "thermo_style    custom step pe pxy\n"
            "thermo_modify   norm no format float %%.17g\n"
            "run             0\n"
            "print           \"MOTORNET_LAMMPS pe $(pe:%%.17g) pxy $(pxy:%%.17g)\"\n",
            Ka);
    rc = close_checked(f, inpath, err, errlen);
    f = NULL;

out:
    if (f)
        fclose(f);
    free(btype);
    free(bnx);
    free(img);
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
        return fail(err, errlen, "export_lammps: '%s': out of memory%s", path, "");
    }
    net_initial_state(n, gamma, perturb, pos);
    int rc = export_lammps(n, pos, gamma, path, err, errlen);
    free(pos);
    net_free(n);
    return rc;
}
