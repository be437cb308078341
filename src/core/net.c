/* net.c - builds the diluted phantom triangular network of docs/MODEL.md: phantoms, dilution,
 * pruning (net_lattice.c), then nodes, bonds and bending triples, symmetry-breaking noise,
 * strands (net_strand.c) and motors. No I/O and no globals: errors go out through err. */
#include "net.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "net_impl.h"

/* Unit vectors of the three filament directions (0, 60, 120 deg). */
static const double dir_x[3] = {1.0, 0.5, -0.5};
#define HALF_SQRT3 0.86602540378443864676
static const double dir_y[3] = {0.0, HALF_SQRT3, HALF_SQRT3};

void net_params_default(net_params *p)
{
    p->W = 16;
    p->Q = 0.25;
    p->kappa = 1e-3;
    p->rho_m = 0.0;
    p->f0 = 0.0;
    p->motor = MOTOR_DIPOLE;
    p->span = MOTOR_SPAN_STRAND;
    p->n_sub = 2;
    p->motor_eps = 1e-4;
    p->seed = 1;
}

double net_memory_estimate(const net_params *p)
{
    const double KiB = 1024.0;
    double w2 = (double)p->W * (double)p->W, q = p->Q > 0 ? p->Q : 0;
    double nodes = w2 + 3.0 * w2 * (1.0 - q) * (p->n_sub > 1 ? p->n_sub - 1 : 0);
    double fill = 2.5 * KiB + 12.5 * KiB * fmax(0.0, 1.0 - q / 0.25);
    double grow = p->W > 8 ? log2((double)p->W) / 6.0 : 0.5;
    /* The strand table (net_strands_find: seven ints per bond, room for as many strands as
     * bonds, plus its scratch), for either span: motors are drawn from it. */
    double strands = 36.0 * 3.0 * w2 * (1.0 - q) * p->n_sub;
    return 8.0 * KiB * KiB + 1.1 * KiB * nodes + fill * w2 * grow + strands;
}

int net_params_check(const net_params *p, char *err, size_t errlen)
{
    /* Every message starts with the parameter's name, so the CLI can show it as is. The
     * comparisons are written so that NaN fails them. */
    if (p->W < 8 || p->W % 2 != 0) {
        err_set(err, errlen, "W: %d is out of range (W must be even, W >= 8)", p->W);
        return -1;
    }
    if (p->n_sub < 1) {
        err_set(err, errlen, "n_sub: %d is out of range (n_sub >= 1)", p->n_sub);
        return -1;
    }
    /* All indices are int: the full lattice's node count (times 2 for coordinates) and bond
     * count must fit. */
    double w2 = (double)p->W * (double)p->W;
    if (2.0 * w2 * (2.0 + 3.0 * (p->n_sub - 1)) > INT_MAX || 3.0 * w2 * p->n_sub > INT_MAX) {
        err_set(err, errlen, "W and n_sub give too many nodes for int indices (W = %d, n_sub = %d)",
                p->W, p->n_sub);
        return -1;
    }
    if (!(p->Q >= 0.0 && p->Q < 1.0)) {
        err_set(err, errlen, "Q: %.15g is out of range (0 <= Q < 1)", p->Q);
        return -1;
    }
    if (!(p->kappa >= 0.0 && isfinite(p->kappa))) {
        err_set(err, errlen, "kappa: %.15g is out of range (kappa >= 0)", p->kappa);
        return -1;
    }
    if (!(p->rho_m >= 0.0 && isfinite(p->rho_m))) {
        err_set(err, errlen, "rho_M: %.15g is out of range (rho_M >= 0)", p->rho_m);
        return -1;
    }
    if (!(p->f0 >= 0.0 && p->f0 <= 1.0)) {
        err_set(err, errlen, "f0: %.15g is out of range (0 <= f0 <= 1, in units of mu)", p->f0);
        return -1;
    }
    if (p->motor != MOTOR_DIPOLE && p->motor != MOTOR_RESTLENGTH) {
        err_set(err, errlen, "motor must be dipole (0) or restlength (1) (got %d)", (int)p->motor);
        return -1;
    }
    if (p->span != MOTOR_SPAN_SEGMENT && p->span != MOTOR_SPAN_STRAND) {
        err_set(err, errlen, "motor_span must be segment (0) or strand (1) (got %d)", (int)p->span);
        return -1;
    }
    if (!(p->motor_eps > 0.0 && isfinite(p->motor_eps))) {
        err_set(err, errlen, "motor_eps: %.15g is out of range (motor_eps > 0, in l0)",
                p->motor_eps);
        return -1;
    }
    return 0;
}

/* (Re)allocates the n_motors motor arrays: zeroed, no strand, one segment long. */
static int motors_alloc(net *n, int n_motors)
{
    free(n->motor_i);
    free(n->motor_j);
    free(n->motor_nx);
    free(n->motor_ny);
    free(n->motor_strand);
    free(n->motor_len);
    size_t nm = (size_t)n_motors + 1;
    n->n_motors = n_motors;
    n->motor_i = calloc(nm, sizeof *n->motor_i);
    n->motor_j = calloc(nm, sizeof *n->motor_j);
    n->motor_nx = calloc(nm, sizeof *n->motor_nx);
    n->motor_ny = calloc(nm, sizeof *n->motor_ny);
    n->motor_strand = malloc(nm * sizeof *n->motor_strand);
    n->motor_len = malloc(nm * sizeof *n->motor_len);
    if (!n->motor_i || !n->motor_j || !n->motor_nx || !n->motor_ny || !n->motor_strand ||
        !n->motor_len)
        return -1;
    for (size_t m = 0; m < nm; m++) {
        n->motor_strand[m] = -1;
        n->motor_len[m] = 1;
    }
    return 0;
}

net *net_alloc(int n_nodes, int n_bonds, int n_tri, int n_motors)
{
    if (n_nodes < 0 || n_bonds < 0 || n_tri < 0 || n_motors < 0)
        return NULL;
    net *n = calloc(1, sizeof *n);
    if (!n)
        return NULL;
    n->n_nodes = n_nodes;
    n->n_bonds = n_bonds;
    n->n_tri = n_tri;
    n->mu = 1.0;
    /* At least one element each, so that a NULL always means allocation failure (calloc(0)
     * may legally return NULL) and an empty network is still a valid struct. */
    size_t nn = (size_t)n_nodes + 1, nb = (size_t)n_bonds + 1, nt = (size_t)n_tri + 1;
    n->pos0 = calloc(2 * nn, sizeof *n->pos0);
    n->noise = calloc(2 * nn, sizeof *n->noise);
    n->is_crosslink = calloc(nn, sizeof *n->is_crosslink);
    n->node_fil = calloc(nn, sizeof *n->node_fil);
    n->bond_a = calloc(nb, sizeof *n->bond_a);
    n->bond_c = calloc(nb, sizeof *n->bond_c);
    n->bond_nx = calloc(nb, sizeof *n->bond_nx);
    n->bond_ny = calloc(nb, sizeof *n->bond_ny);
    n->bond_rest = calloc(nb, sizeof *n->bond_rest);
    n->bond_fil = calloc(nb, sizeof *n->bond_fil);
    n->tri_b1 = calloc(nt, sizeof *n->tri_b1);
    n->tri_b2 = calloc(nt, sizeof *n->tri_b2);
    if (motors_alloc(n, n_motors) != 0 || !n->pos0 || !n->noise || !n->is_crosslink ||
        !n->node_fil || !n->bond_a || !n->bond_c || !n->bond_nx || !n->bond_ny || !n->bond_rest ||
        !n->bond_fil || !n->tri_b1 || !n->tri_b2) {
        net_free(n);
        return NULL;
    }
    return n;
}

void net_free(net *n)
{
    if (!n)
        return;
    free(n->pos0);
    free(n->noise);
    free(n->is_crosslink);
    free(n->node_fil);
    free(n->bond_a);
    free(n->bond_c);
    free(n->bond_nx);
    free(n->bond_ny);
    free(n->bond_rest);
    free(n->bond_fil);
    free(n->tri_b1);
    free(n->tri_b2);
    free(n->motor_i);
    free(n->motor_j);
    free(n->motor_nx);
    free(n->motor_ny);
    free(n->motor_strand);
    free(n->motor_len);
    net_strands_clear(n);
    free(n);
}

int net_maxwell_count(const net *n, int with_bending)
{
    return 2 * n->n_nodes - 2 - n->n_bonds - (with_bending ? n->n_tri : 0);
}

void net_initial_state(const net *n, double gamma, double amp, double *pos)
{
    for (int k = 0; k < n->n_nodes; k++) {
        double x = n->pos0[2 * k], y = n->pos0[2 * k + 1];
        pos[2 * k] = x + gamma * y + amp * n->noise[2 * k];
        pos[2 * k + 1] = y + amp * n->noise[2 * k + 1];
    }
}

/* Wraps x into [0, len); the second test catches x = -tiny, which rounds to len. */
static double wrap(double x, double len)
{
    x -= len * floor(x / len);
    if (x >= len)
        x -= len;
    return x;
}

/* ---- Generation ------------------------------------------------------------------------
 * net_build's steps share one build_ctx: the lattice and the maps from lattice segments and
 * node keys to the network's nodes and bonds. */

typedef struct {
    lattice L;
    int *node_of_key; /* 2 V: node id of each node key, -1 unused */
    int *mid0;        /* 3 V: first mid-node of each present segment */
    int *seg_fil;     /* 3 V: piece id */
    int *seg_bond0;   /* 3 V: first bond */
    int n_nodes, n_seg, n_tri, n_fil;
    int phantom_count[3], n_diluted, n_pieces_diluted;
} build_ctx;

static void ctx_free(build_ctx *c)
{
    free(c->node_of_key);
    free(c->mid0);
    free(c->seg_fil);
    free(c->seg_bond0);
    lattice_free(&c->L);
}

/* (1) Phantoms and (2) dilution: the draw order is part of the design, so that a seed gives
 * the same network everywhere. */
static void draw_lattice(build_ctx *c, const net_params *p, gsl_rng *r)
{
    lattice *L = &c->L;
    for (int v = 0; v < L->V; v++) {
        L->phantom[v] = (unsigned char)gsl_rng_uniform_int(r, 3);
        c->phantom_count[L->phantom[v]]++;
    }
    for (int seg = 0; seg < 3 * L->V; seg++) {
        L->present[seg] = !(gsl_rng_uniform(r) < p->Q);
        c->n_diluted += L->present[seg];
    }
    c->n_pieces_diluted = lattice_piece_count(L);
}

/* Numbers the nodes vertex by vertex (crosslink node, phantom node, then the mid-nodes of
 * the segments starting there), so that neighbours in space are close in memory; counts
 * segments and bending triples. */
static void number_nodes(build_ctx *c, int n_sub)
{
    const lattice *L = &c->L;
    const int V = L->V;
    for (int k = 0; k < 2 * V; k++)
        c->node_of_key[k] = -1;
    for (int v = 0; v < V; v++)
        for (int d = 0; d < 3; d++)
            if (lattice_touches(L, v, d))
                c->node_of_key[lattice_node_key(L, v, d)] = -2; /* used; numbered below */
    for (int v = 0; v < V; v++) {
        for (int k = 2 * v; k <= 2 * v + 1; k++)
            if (c->node_of_key[k] == -2)
                c->node_of_key[k] = c->n_nodes++;
        for (int d = 0; d < 3; d++) {
            int seg = 3 * v + d;
            c->mid0[seg] = -1;
            if (!L->present[seg])
                continue;
            c->mid0[seg] = c->n_nodes;
            c->n_nodes += n_sub - 1;
            c->n_seg++;
            /* Internal triples plus one across the vertex into the next segment of the line. */
            c->n_tri += n_sub - 1 + L->present[3 * L->nb[seg] + d];
        }
    }
}

/* Node positions wrapped into the primary box, crosslink flags, piece ids. */
static void place_nodes(const build_ctx *c, net *n)
{
    const lattice *L = &c->L;
    const int W = L->W, n_sub = n->n_sub;
    for (int v = 0; v < L->V; v++) {
        int i = v % W, j = v / W;
        double xv = i + 0.5 * (j % 2), yv = j * HALF_SQRT3;
        for (int ph = 0; ph <= 1; ph++) {
            int id = c->node_of_key[2 * v + ph];
            if (id < 0)
                continue;
            n->pos0[2 * id] = xv;
            n->pos0[2 * id + 1] = yv;
            n->is_crosslink[id] = !ph && lattice_is_crosslink(L, v);
            /* The piece of the lowest direction using this node that touches it. */
            for (int d = 0; d < 3; d++) {
                if ((L->phantom[v] == d) != ph || !lattice_touches(L, v, d))
                    continue;
                int seg = L->present[3 * v + d] ? 3 * v + d : 3 * L->pv[3 * v + d] + d;
                n->node_fil[id] = c->seg_fil[seg];
                break;
            }
        }
        for (int d = 0; d < 3; d++) {
            int seg = 3 * v + d;
            for (int k = 1; k < n_sub && L->present[seg]; k++) {
                int id = c->mid0[seg] + k - 1;
                n->pos0[2 * id] = wrap(xv + k * n->s * dir_x[d], n->Lx);
                n->pos0[2 * id + 1] = wrap(yv + k * n->s * dir_y[d], n->Ly);
                n->node_fil[id] = c->seg_fil[seg];
            }
        }
    }
    for (int id = 0; id < n->n_nodes; id++)
        n->n_crosslinks += n->is_crosslink[id];
}

/* Bonds, segment by segment, oriented a -> c along the filament direction. The image shift
 * makes d = r_c - r_a + nx (Lx, 0) + ny (0, Ly) the intended lattice bond vector. */
static void place_bonds(build_ctx *c, net *n)
{
    const lattice *L = &c->L;
    const int n_sub = n->n_sub;
    const double s = n->s;
    int b = 0;
    for (int seg = 0; seg < 3 * L->V; seg++) {
        c->seg_bond0[seg] = -1;
        if (!L->present[seg])
            continue;
        int v = seg / 3, d = seg % 3, u = L->nb[seg];
        int first = c->node_of_key[lattice_node_key(L, v, d)];
        int last = c->node_of_key[lattice_node_key(L, u, d)];
        double dx = s * dir_x[d], dy = s * dir_y[d];
        c->seg_bond0[seg] = b;
        for (int k = 0; k < n_sub; k++, b++) {
            int a = k == 0 ? first : c->mid0[seg] + k - 1;
            int cc = k == n_sub - 1 ? last : c->mid0[seg] + k;
            double xa = n->pos0[2 * a], ya = n->pos0[2 * a + 1];
            double xc = n->pos0[2 * cc], yc = n->pos0[2 * cc + 1];
            n->bond_a[b] = a;
            n->bond_c[b] = cc;
            n->bond_ny[b] = (int)lround((ya + dy - yc) / n->Ly);
            n->bond_nx[b] = (int)lround((xa + dx - xc) / n->Lx);
            n->bond_rest[b] = s;
            n->bond_fil[b] = c->seg_fil[seg];
        }
    }
}

/* Bending triples: consecutive bonds inside a segment, then across the vertex into the next
 * segment of the same line if it is there (never across a crosslink's filaments). */
static void place_triples(const build_ctx *c, net *n)
{
    const lattice *L = &c->L;
    const int n_sub = n->n_sub;
    int t = 0;
    for (int seg = 0; seg < 3 * L->V; seg++) {
        if (!L->present[seg])
            continue;
        int b0 = c->seg_bond0[seg], next = 3 * L->nb[seg] + seg % 3;
        for (int k = 0; k < n_sub - 1; k++, t++) {
            n->tri_b1[t] = b0 + k;
            n->tri_b2[t] = b0 + k + 1;
        }
        if (L->present[next]) {
            n->tri_b1[t] = b0 + n_sub - 1;
            n->tri_b2[t] = c->seg_bond0[next];
            t++;
        }
    }
}

/* The network's header: box, moduli, motor settings, generation statistics. */
static void set_header(net *n, const net_params *p, const build_ctx *c)
{
    n->W = p->W;
    n->n_sub = p->n_sub;
    n->Lx = p->W;
    n->Ly = p->W * HALF_SQRT3;
    n->mu = 1.0;
    n->kappa = p->kappa;
    n->s = 1.0 / p->n_sub;
    n->f0 = p->f0;
    n->motor_eps = p->motor_eps;
    n->motor = p->motor;
    n->span = p->span;
    n->n_filaments = c->n_fil;
    n->n_segments_built = 3 * c->L.V;
    n->n_segments_diluted = c->n_diluted;
    n->n_segments = c->n_seg;
    for (int d = 0; d < 3; d++)
        n->phantom_count[d] = c->phantom_count[d];
    n->n_pieces_diluted = c->n_pieces_diluted;
    n->mean_length_diluted =
        c->n_pieces_diluted > 0 ? (double)c->n_diluted / c->n_pieces_diluted : 0.0;
}

/* (5) Motors, drawn last: a partial Fisher-Yates shuffle picks n_motors distinct candidate
 * strands, listed in strand order (for the segment span: segment-id order). */
static int draw_motors(net *n, const net_params *p, double want, gsl_rng *r, char *err,
                       size_t errlen)
{
    int *cand = malloc(sizeof(int) * (size_t)(n->n_strands + 1)), n_cand = 0;
    if (!cand) {
        err_set(err, errlen, "out of memory placing motors (W = %d)", p->W);
        return -1;
    }
    for (int k = 0; k < n->n_strands; k++)
        if (net_strand_is_candidate(n, k, p->span))
            cand[n_cand++] = k;
    n->n_motor_candidates = n_cand;
    if (want > n_cand || motors_alloc(n, (int)want) != 0) {
        if (want > n_cand)
            err_set(err, errlen,
                    "rho_m = %g asks for %.0f motors but only %d %s lie between two crosslinks "
                    "(W = %d, Q = %g, seed = %llu)",
                    p->rho_m, want, n_cand, p->span == MOTOR_SPAN_STRAND ? "strands" : "segments",
                    p->W, p->Q, (unsigned long long)p->seed);
        else
            err_set(err, errlen, "out of memory for %.0f motors", want);
        free(cand);
        return -1;
    }
    for (int m = 0; m < n->n_motors; m++) {
        int pick = m + (int)gsl_rng_uniform_int(r, (unsigned long)(n_cand - m));
        int tmp = cand[m];
        cand[m] = cand[pick];
        cand[pick] = tmp;
        net_motor_place(n, m, cand[m]);
    }
    free(cand);
    return 0;
}

net *net_build(const net_params *p, char *err, size_t errlen)
{
    if (net_params_check(p, err, errlen) != 0)
        return NULL;
    const int W = p->W, V = W * W, n_sub = p->n_sub;
    const double want = round(p->rho_m * W * (W * HALF_SQRT3));
    build_ctx c;
    memset(&c, 0, sizeof c);
    net *n = NULL;
    gsl_rng *r = NULL;
    if (lattice_alloc(&c.L, W) != 0) {
        err_set(err, errlen, "out of memory building the lattice (W = %d)", W);
        return NULL;
    }
    c.node_of_key = malloc(2 * (size_t)V * sizeof *c.node_of_key);
    c.mid0 = malloc(3 * (size_t)V * sizeof *c.mid0);
    c.seg_fil = malloc(3 * (size_t)V * sizeof *c.seg_fil);
    c.seg_bond0 = malloc(3 * (size_t)V * sizeof *c.seg_bond0);
    r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!c.node_of_key || !c.mid0 || !c.seg_fil || !c.seg_bond0 || !r)
        goto oom;
    gsl_rng_set(r, (unsigned long)p->seed);

    draw_lattice(&c, p, r);
    /* (3) Pruning to a fixpoint, then the largest cluster (no RNG). */
    if (lattice_prune(&c.L, n_sub) != 0)
        goto oom;
    c.n_fil = lattice_piece_ids(&c.L, c.seg_fil);
    number_nodes(&c, n_sub);

    n = net_alloc(c.n_nodes, c.n_seg * n_sub, c.n_tri, 0);
    if (!n)
        goto oom;
    set_header(n, p, &c);
    place_nodes(&c, n);
    place_bonds(&c, n);
    place_triples(&c, n);
    /* (4) Noise, drawn before the motors so it does not depend on rho_m, f0 or the span. */
    for (int k = 0; k < 2 * c.n_nodes; k++)
        n->noise[k] = gsl_ran_gaussian_ziggurat(r, 1.0);
    if (net_strands_find(n) != 0)
        goto oom;
    if (draw_motors(n, p, want, r, err, errlen) != 0)
        goto fail;
    gsl_rng_free(r);
    ctx_free(&c);
    return n;

oom:
    err_set(err, errlen, "out of memory building the network (W = %d, n_sub = %d)", W, n_sub);
fail:
    net_free(n);
    if (r)
        gsl_rng_free(r);
    ctx_free(&c);
    return NULL;
}
