/* net.c - builds the diluted phantom triangular network of MODEL.md: lattice, phantoms,
 * dilution, mid-nodes, image shifts, bending triples, pruning to a fixpoint, largest cluster,
 * symmetry-breaking noise and motors. No I/O and no globals: errors go out through err. */
#include "net.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Unit vectors of the three filament directions (0, 60, 120 deg). */
static const double dir_x[3] = {1.0, 0.5, -0.5};
#define HALF_SQRT3 0.86602540378443864676
static const double dir_y[3] = {0.0, HALF_SQRT3, HALF_SQRT3};

__attribute__((format(printf, 3, 4))) static void set_err(char *err, size_t errlen, const char *fmt,
                                                          ...)
{
    if (!err || errlen == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

void net_params_default(net_params *p)
{
    p->W = 16;
    p->Q = 0.25;
    p->kappa = 1e-3;
    p->rho_m = 0.0;
    p->f0 = 0.0;
    p->motor = MOTOR_DIPOLE;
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
    return 8.0 * KiB * KiB + 1.1 * KiB * nodes + fill * w2 * grow;
}

int net_params_check(const net_params *p, char *err, size_t errlen)
{
    /* Every message starts with the parameter's name, so the CLI can show it as is. The
     * comparisons are written so that NaN fails them. */
    if (p->W < 8 || p->W % 2 != 0) {
        set_err(err, errlen, "W must be even and >= 8 (got %d)", p->W);
        return -1;
    }
    if (p->n_sub < 1) {
        set_err(err, errlen, "n_sub must be >= 1 (got %d)", p->n_sub);
        return -1;
    }
    /* All indices are int: the full lattice's node count (times 2 for coordinates) and bond
     * count must fit. */
    double w2 = (double)p->W * (double)p->W;
    if (2.0 * w2 * (2.0 + 3.0 * (p->n_sub - 1)) > INT_MAX || 3.0 * w2 * p->n_sub > INT_MAX) {
        set_err(err, errlen, "W and n_sub give too many nodes for int indices (W = %d, n_sub = %d)",
                p->W, p->n_sub);
        return -1;
    }
    if (!(p->Q >= 0.0 && p->Q < 1.0)) {
        set_err(err, errlen, "Q must be in [0, 1) (got %g)", p->Q);
        return -1;
    }
    if (!(p->kappa >= 0.0 && isfinite(p->kappa))) {
        set_err(err, errlen, "kappa must be finite and >= 0 (got %g)", p->kappa);
        return -1;
    }
    if (!(p->rho_m >= 0.0 && isfinite(p->rho_m))) {
        set_err(err, errlen, "rho_m must be finite and >= 0 (got %g)", p->rho_m);
        return -1;
    }
    if (!(p->f0 >= 0.0 && p->f0 <= 1.0)) {
        set_err(err, errlen, "f0 must be in [0, 1] (mu) (got %g)", p->f0);
        return -1;
    }
    if (p->motor != MOTOR_DIPOLE && p->motor != MOTOR_RESTLENGTH) {
        set_err(err, errlen, "motor must be dipole (0) or restlength (1) (got %d)", (int)p->motor);
        return -1;
    }
    if (!(p->motor_eps > 0.0 && isfinite(p->motor_eps))) {
        set_err(err, errlen, "motor_eps must be finite and > 0 (got %g)", p->motor_eps);
        return -1;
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
    n->n_motors = n_motors;
    n->mu = 1.0;
    /* At least one element each, so that a NULL always means allocation failure (calloc(0)
     * may legally return NULL) and an empty network is still a valid struct. */
    size_t nn = (size_t)n_nodes + 1, nb = (size_t)n_bonds + 1, nt = (size_t)n_tri + 1,
           nm = (size_t)n_motors + 1;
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
    n->motor_i = calloc(nm, sizeof *n->motor_i);
    n->motor_j = calloc(nm, sizeof *n->motor_j);
    n->motor_nx = calloc(nm, sizeof *n->motor_nx);
    n->motor_ny = calloc(nm, sizeof *n->motor_ny);
    n->motor_bond0 = calloc(nm, sizeof *n->motor_bond0);
    if (!n->pos0 || !n->noise || !n->is_crosslink || !n->node_fil || !n->bond_a || !n->bond_c ||
        !n->bond_nx || !n->bond_ny || !n->bond_rest || !n->bond_fil || !n->tri_b1 || !n->tri_b2 ||
        !n->motor_i || !n->motor_j || !n->motor_nx || !n->motor_ny || !n->motor_bond0) {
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
    free(n->motor_bond0);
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

double net_folded_fraction(const net *n, const double *pos, double gamma)
{
    if (n->n_motors == 0)
        return 0.0;
    int folded = 0;
    for (int m = 0; m < n->n_motors; m++) {
        int i = n->motor_i[m], j = n->motor_j[m];
        double rx =
            pos[2 * j] - pos[2 * i] + n->motor_nx[m] * n->Lx + n->motor_ny[m] * gamma * n->Ly;
        double ry = pos[2 * j + 1] - pos[2 * i + 1] + n->motor_ny[m] * n->Ly;
        if (rx * rx + ry * ry < 0.3 * 0.3)
            folded++;
    }
    return (double)folded / n->n_motors;
}

/* ---- Generation ------------------------------------------------------------------------ */

/* The lattice during generation. Vertex v = j W + i; segment 3 v + d runs from v to
 * nb[3 v + d]. Each vertex has two node "keys": 2 v is its crosslink node (shared by the two
 * non-phantom directions), 2 v + 1 its phantom node. */
typedef struct {
    int W, V;
    int *nb;                /* 3 V: neighbour of v along d */
    int *pv;                /* 3 V: the vertex whose neighbour along d is v */
    unsigned char *phantom; /* V: the phantom direction of v */
    unsigned char *present; /* 3 V: segment still there */
    /* Scratch for walking lines (a line has at most 2 W vertices). */
    int *line, *run_start, *run_len;
    unsigned char *visited; /* V */
} lattice;

static void lattice_free(lattice *L)
{
    free(L->nb);
    free(L->pv);
    free(L->phantom);
    free(L->present);
    free(L->line);
    free(L->run_start);
    free(L->run_len);
    free(L->visited);
}

static int lattice_alloc(lattice *L, int W)
{
    memset(L, 0, sizeof *L);
    L->W = W;
    L->V = W * W;
    size_t V = (size_t)L->V;
    L->nb = malloc(3 * V * sizeof *L->nb);
    L->pv = malloc(3 * V * sizeof *L->pv);
    L->phantom = calloc(V, 1);
    L->present = calloc(3 * V, 1);
    L->line = malloc(2 * (size_t)W * sizeof *L->line);
    L->run_start = malloc(2 * (size_t)W * sizeof *L->run_start);
    L->run_len = malloc(2 * (size_t)W * sizeof *L->run_len);
    L->visited = calloc(V, 1);
    if (!L->nb || !L->pv || !L->phantom || !L->present || !L->line || !L->run_start ||
        !L->run_len || !L->visited) {
        lattice_free(L);
        return -1;
    }
    for (int j = 0; j < W; j++) {
        for (int i = 0; i < W; i++) {
            int v = j * W + i, odd = j % 2;
            int to[3][2] = {{i + 1, j}, {i + odd, j + 1}, {i - 1 + odd, j + 1}};
            for (int d = 0; d < 3; d++) {
                int u = ((to[d][1] + W) % W) * W + (to[d][0] + W) % W;
                L->nb[3 * v + d] = u;
                L->pv[3 * u + d] = v;
            }
        }
    }
    return 0;
}

/* The node key a segment of direction d uses at vertex v. */
static int node_key(const lattice *L, int v, int d)
{
    return 2 * v + (L->phantom[v] == d);
}

/* Does some present segment of direction d start or end at v? */
static int touches(const lattice *L, int v, int d)
{
    return L->present[3 * v + d] || L->present[3 * L->pv[3 * v + d] + d];
}

/* A vertex is a crosslink while both its non-phantom directions still touch it. */
static int vertex_is_crosslink(const lattice *L, int v)
{
    for (int d = 0; d < 3; d++)
        if (d != L->phantom[v] && !touches(L, v, d))
            return 0;
    return 1;
}

/* Is v a crosslink of the filament of direction d through it? (Not if d is its phantom.) */
static int crosslink_on(const lattice *L, int v, int d)
{
    return L->phantom[v] != d && vertex_is_crosslink(L, v);
}

/* Collects into L->line the vertices of the line of direction d through start in walking
 * order (segment k of the line runs from line[k] to line[k + 1 mod len]); marks them
 * visited. Returns the length (W for d0, 2 W for d1 and d2). */
static int line_collect(lattice *L, int d, int start)
{
    int len = 0, v = start;
    do {
        L->line[len++] = v;
        L->visited[v] = 1;
        v = L->nb[3 * v + d];
    } while (v != start);
    return len;
}

/* Splits the collected line (length len) into its pieces: maximal runs of present segments,
 * run r being segments run_start[r] .. run_start[r] + run_len[r] - 1 (mod len). Sets *ring
 * when the whole line is intact (one run of length len, closed on itself). */
static int line_runs(lattice *L, int d, int len, int *ring)
{
    int k0 = -1;
    for (int k = 0; k < len; k++)
        if (!L->present[3 * L->line[k] + d]) {
            k0 = k;
            break;
        }
    *ring = (k0 < 0);
    if (*ring) {
        L->run_start[0] = 0;
        L->run_len[0] = len;
        return 1;
    }
    /* Start right after a gap so that no run is split by the wrap of the index. */
    int nr = 0, cur = 0;
    for (int t = 1; t <= len; t++) {
        int k = (k0 + t) % len;
        if (L->present[3 * L->line[k] + d]) {
            if (cur == 0)
                L->run_start[nr] = k;
            cur++;
        } else if (cur > 0) {
            L->run_len[nr++] = cur;
            cur = 0;
        }
    }
    return nr; /* the last step is the gap k0 itself, so no run is left open */
}

/* One pass of MODEL.md's pruning over every line: segments beyond a piece's first and last
 * crosslink go, pieces (and intact rings) with fewer than two crosslinks go. Returns how many
 * segments were removed; the caller repeats until 0, because removals change crosslinks. */
static int prune_sweep(lattice *L)
{
    int removed = 0;
    for (int d = 0; d < 3; d++) {
        memset(L->visited, 0, (size_t)L->V);
        for (int start = 0; start < L->V; start++) {
            if (L->visited[start])
                continue;
            int len = line_collect(L, d, start), ring;
            int nr = line_runs(L, d, len, &ring);
            for (int r = 0; r < nr; r++) {
                int s0 = L->run_start[r], rl = L->run_len[r];
                /* Vertex t of the run (t = 0..rl) is line[s0 + t]; a ring has rl vertices. */
                int nvert = ring ? rl : rl + 1, first = -1, last = -1, nxl = 0;
                for (int t = 0; t < nvert; t++)
                    if (crosslink_on(L, L->line[(s0 + t) % len], d)) {
                        if (first < 0)
                            first = t;
                        last = t;
                        nxl++;
                    }
                if (ring && nxl >= 2)
                    continue; /* a closed ring has no ends to trim */
                for (int t = 0; t < rl; t++) {
                    /* Segment t joins vertices t and t + 1: kept only between two crosslinks. */
                    int keep = nxl >= 2 && t >= first && t < last;
                    int seg = 3 * L->line[(s0 + t) % len] + d;
                    if (!keep && L->present[seg]) {
                        L->present[seg] = 0;
                        removed++;
                    }
                }
            }
        }
    }
    return removed;
}

/* Number of filament pieces (maximal runs of present segments, intact rings included). */
static int piece_count(lattice *L)
{
    int n_pieces = 0;
    for (int d = 0; d < 3; d++) {
        memset(L->visited, 0, (size_t)L->V);
        for (int start = 0; start < L->V; start++) {
            if (L->visited[start])
                continue;
            int len = line_collect(L, d, start), ring;
            int nr = line_runs(L, d, len, &ring);
            n_pieces += nr;
        }
    }
    return n_pieces;
}

/* Numbers the pieces (seg_fil[seg] = piece id, -1 for absent segments); returns their count. */
static int piece_ids(lattice *L, int *seg_fil)
{
    int id = 0;
    for (int k = 0; k < 3 * L->V; k++)
        seg_fil[k] = -1;
    for (int d = 0; d < 3; d++) {
        memset(L->visited, 0, (size_t)L->V);
        for (int start = 0; start < L->V; start++) {
            if (L->visited[start])
                continue;
            int len = line_collect(L, d, start), ring;
            int nr = line_runs(L, d, len, &ring);
            for (int r = 0; r < nr; r++, id++)
                for (int t = 0; t < L->run_len[r]; t++)
                    seg_fil[3 * L->line[(L->run_start[r] + t) % len] + d] = id;
        }
    }
    return id;
}

static int uf_find(int *parent, int x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]]; /* path halving */
        x = parent[x];
    }
    return x;
}

/* Keeps only the largest connected cluster (by node count, mid-nodes included; ties go to
 * the cluster holding the lowest node key, so the choice is deterministic). Crosslinks are
 * unaffected: every segment at a node is in that node's cluster. */
static int keep_largest_cluster(lattice *L, int n_sub)
{
    int K = 2 * L->V;
    int *parent = malloc((size_t)K * sizeof *parent);
    long *size = calloc((size_t)K, sizeof *size);
    unsigned char *used = calloc((size_t)K, 1);
    if (!parent || !size || !used) {
        free(parent);
        free(size);
        free(used);
        return -1;
    }
    for (int k = 0; k < K; k++)
        parent[k] = k;
    for (int v = 0; v < L->V; v++)
        for (int d = 0; d < 3; d++) {
            if (!L->present[3 * v + d])
                continue;
            int a = node_key(L, v, d), c = node_key(L, L->nb[3 * v + d], d);
            used[a] = used[c] = 1;
            int ra = uf_find(parent, a), rc = uf_find(parent, c);
            if (ra < rc)
                parent[rc] = ra;
            else if (rc < ra)
                parent[ra] = rc;
        }
    for (int v = 0; v < L->V; v++)
        for (int d = 0; d < 3; d++)
            if (L->present[3 * v + d])
                size[uf_find(parent, node_key(L, v, d))] += n_sub - 1;
    for (int k = 0; k < K; k++)
        if (used[k])
            size[uf_find(parent, k)]++;
    int best = -1;
    for (int k = 0; k < K; k++) {
        if (!used[k])
            continue;
        int r = uf_find(parent, k);
        if (best < 0 || size[r] > size[best])
            best = r;
    }
    for (int v = 0; v < L->V; v++)
        for (int d = 0; d < 3; d++)
            if (L->present[3 * v + d] && uf_find(parent, node_key(L, v, d)) != best)
                L->present[3 * v + d] = 0;
    free(parent);
    free(size);
    free(used);
    return 0;
}

/* Wraps x into [0, len); the second test catches x = -tiny, which rounds to len. */
static double wrap(double x, double len)
{
    x -= len * floor(x / len);
    if (x >= len)
        x -= len;
    return x;
}

net *net_build(const net_params *p, char *err, size_t errlen)
{
    if (net_params_check(p, err, errlen) != 0)
        return NULL;

    const int W = p->W, V = W * W, n_sub = p->n_sub;
    const double s = 1.0 / n_sub, Lx = W, Ly = W * HALF_SQRT3;
    lattice L;
    net *n = NULL;
    gsl_rng *r = NULL;
    int *node_of_key = NULL, *mid0 = NULL, *seg_fil = NULL, *seg_bond0 = NULL, *cand = NULL;

    if (lattice_alloc(&L, W) != 0) {
        set_err(err, errlen, "out of memory building the lattice (W = %d)", W);
        return NULL;
    }
    node_of_key = malloc(2 * (size_t)V * sizeof *node_of_key);
    mid0 = malloc(3 * (size_t)V * sizeof *mid0);
    seg_fil = malloc(3 * (size_t)V * sizeof *seg_fil);
    seg_bond0 = malloc(3 * (size_t)V * sizeof *seg_bond0);
    cand = malloc(3 * (size_t)V * sizeof *cand);
    r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!node_of_key || !mid0 || !seg_fil || !seg_bond0 || !cand || !r)
        goto oom;
    gsl_rng_set(r, (unsigned long)p->seed);

    /* (1) Phantoms and (2) dilution: the draw order is part of the design, so that a seed
     * gives the same network everywhere. */
    int phantom_count[3] = {0, 0, 0};
    for (int v = 0; v < V; v++) {
        L.phantom[v] = (unsigned char)gsl_rng_uniform_int(r, 3);
        phantom_count[L.phantom[v]]++;
    }
    int n_diluted = 0;
    for (int seg = 0; seg < 3 * V; seg++) {
        L.present[seg] = !(gsl_rng_uniform(r) < p->Q);
        n_diluted += L.present[seg];
    }
    int n_pieces_diluted = piece_count(&L);

    /* (3) Pruning to a fixpoint, then the largest cluster (no RNG). */
    while (prune_sweep(&L) > 0)
        ;
    if (keep_largest_cluster(&L, n_sub) != 0)
        goto oom;
    int n_fil = piece_ids(&L, seg_fil);

    /* Number the nodes vertex by vertex (crosslink node, phantom node, then the mid-nodes of
     * the segments starting there), so that neighbours in space are close in memory. */
    int n_nodes = 0, n_seg = 0, n_tri = 0;
    for (int k = 0; k < 2 * V; k++)
        node_of_key[k] = -1;
    for (int v = 0; v < V; v++)
        for (int d = 0; d < 3; d++)
            if (touches(&L, v, d))
                node_of_key[node_key(&L, v, d)] = -2; /* used; numbered below */
    for (int v = 0; v < V; v++) {
        for (int k = 2 * v; k <= 2 * v + 1; k++)
            if (node_of_key[k] == -2)
                node_of_key[k] = n_nodes++;
        for (int d = 0; d < 3; d++) {
            int seg = 3 * v + d;
            mid0[seg] = -1;
            if (!L.present[seg])
                continue;
            mid0[seg] = n_nodes;
            n_nodes += n_sub - 1;
            n_seg++;
            /* Internal triples plus one across the vertex into the next segment of the line. */
            n_tri += n_sub - 1 + L.present[3 * L.nb[seg] + d];
        }
    }

    /* Motor candidates: segments whose two end nodes are crosslinks, in segment-id order. */
    int n_cand = 0;
    for (int seg = 0; seg < 3 * V; seg++) {
        int v = seg / 3, d = seg % 3, u = L.nb[seg];
        if (L.present[seg] && crosslink_on(&L, v, d) && crosslink_on(&L, u, d))
            cand[n_cand++] = seg;
    }
    double want = round(p->rho_m * Lx * Ly);
    if (want > n_cand) {
        set_err(err, errlen,
                "rho_m = %g asks for %.0f motors but only %d segments lie between two "
                "crosslinks (W = %d, Q = %g, seed = %llu)",
                p->rho_m, want, n_cand, W, p->Q, (unsigned long long)p->seed);
        goto fail;
    }
    int n_motors = (int)lround(p->rho_m * Lx * Ly);

    n = net_alloc(n_nodes, n_seg * n_sub, n_tri, n_motors);
    if (!n)
        goto oom;
    n->W = W;
    n->n_sub = n_sub;
    n->Lx = Lx;
    n->Ly = Ly;
    n->mu = 1.0;
    n->kappa = p->kappa;
    n->s = s;
    n->f0 = p->f0;
    n->motor_eps = p->motor_eps;
    n->motor = p->motor;
    n->n_filaments = n_fil;
    n->n_segments_built = 3 * V;
    n->n_segments_diluted = n_diluted;
    n->n_segments = n_seg;
    n->n_motor_candidates = n_cand;
    for (int d = 0; d < 3; d++)
        n->phantom_count[d] = phantom_count[d];
    n->n_pieces_diluted = n_pieces_diluted;
    n->mean_length_diluted = n_pieces_diluted > 0 ? (double)n_diluted / n_pieces_diluted : 0.0;

    /* Nodes: positions wrapped into the primary box, crosslink flags, piece ids. */
    for (int v = 0; v < V; v++) {
        int i = v % W, j = v / W;
        double xv = i + 0.5 * (j % 2), yv = j * HALF_SQRT3;
        for (int ph = 0; ph <= 1; ph++) {
            int id = node_of_key[2 * v + ph];
            if (id < 0)
                continue;
            n->pos0[2 * id] = xv;
            n->pos0[2 * id + 1] = yv;
            n->is_crosslink[id] = !ph && vertex_is_crosslink(&L, v);
            /* The piece of the lowest direction using this node that touches it. */
            for (int d = 0; d < 3; d++) {
                if ((L.phantom[v] == d) != ph || !touches(&L, v, d))
                    continue;
                int seg = L.present[3 * v + d] ? 3 * v + d : 3 * L.pv[3 * v + d] + d;
                n->node_fil[id] = seg_fil[seg];
                break;
            }
        }
        for (int d = 0; d < 3; d++) {
            int seg = 3 * v + d;
            for (int k = 1; k < n_sub && L.present[seg]; k++) {
                int id = mid0[seg] + k - 1;
                n->pos0[2 * id] = wrap(xv + k * s * dir_x[d], Lx);
                n->pos0[2 * id + 1] = wrap(yv + k * s * dir_y[d], Ly);
                n->node_fil[id] = seg_fil[seg];
            }
        }
    }
    for (int id = 0; id < n_nodes; id++)
        n->n_crosslinks += n->is_crosslink[id];

    /* Bonds, segment by segment, oriented a -> c along the filament direction. The image
     * shift makes d = r_c - r_a + nx (Lx, 0) + ny (0, Ly) the intended lattice bond vector. */
    int b = 0;
    for (int seg = 0; seg < 3 * V; seg++) {
        seg_bond0[seg] = -1;
        if (!L.present[seg])
            continue;
        int v = seg / 3, d = seg % 3, u = L.nb[seg];
        int first = node_of_key[node_key(&L, v, d)], last = node_of_key[node_key(&L, u, d)];
        double dx = s * dir_x[d], dy = s * dir_y[d];
        seg_bond0[seg] = b;
        for (int k = 0; k < n_sub; k++, b++) {
            int a = k == 0 ? first : mid0[seg] + k - 1;
            int c = k == n_sub - 1 ? last : mid0[seg] + k;
            double xa = n->pos0[2 * a], ya = n->pos0[2 * a + 1];
            double xc = n->pos0[2 * c], yc = n->pos0[2 * c + 1];
            n->bond_a[b] = a;
            n->bond_c[b] = c;
            n->bond_ny[b] = (int)lround((ya + dy - yc) / Ly);
            n->bond_nx[b] = (int)lround((xa + dx - xc) / Lx);
            n->bond_rest[b] = s;
            n->bond_fil[b] = seg_fil[seg];
        }
    }

    /* Bending triples: consecutive bonds inside a segment, then across the vertex into the
     * next segment of the same line if it is there (never across a crosslink's filaments). */
    int t = 0;
    for (int seg = 0; seg < 3 * V; seg++) {
        if (!L.present[seg])
            continue;
        int b0 = seg_bond0[seg], next = 3 * L.nb[seg] + seg % 3;
        for (int k = 0; k < n_sub - 1; k++, t++) {
            n->tri_b1[t] = b0 + k;
            n->tri_b2[t] = b0 + k + 1;
        }
        if (L.present[next]) {
            n->tri_b1[t] = b0 + n_sub - 1;
            n->tri_b2[t] = seg_bond0[next];
            t++;
        }
    }

    /* (4) Noise, drawn before the motors so it does not depend on rho_m or f0. */
    for (int k = 0; k < 2 * n_nodes; k++)
        n->noise[k] = gsl_ran_gaussian_ziggurat(r, 1.0);

    /* (5) Motors: a partial Fisher-Yates shuffle picks n_motors distinct candidates. */
    for (int m = 0; m < n_motors; m++) {
        int pick = m + (int)gsl_rng_uniform_int(r, (unsigned long)(n_cand - m));
        int tmp = cand[m];
        cand[m] = cand[pick];
        cand[pick] = tmp;
        int b0 = seg_bond0[cand[m]];
        n->motor_bond0[m] = b0;
        n->motor_i[m] = n->bond_a[b0];
        n->motor_j[m] = n->bond_c[b0 + n_sub - 1];
        for (int k = 0; k < n_sub; k++) {
            n->motor_nx[m] += n->bond_nx[b0 + k];
            n->motor_ny[m] += n->bond_ny[b0 + k];
            /* Restlength model: delta = f0 l0 / mu shared over the segment's bonds. */
            if (p->motor == MOTOR_RESTLENGTH)
                n->bond_rest[b0 + k] = s - p->f0 / n_sub;
        }
    }

    gsl_rng_free(r);
    free(node_of_key);
    free(mid0);
    free(seg_fil);
    free(seg_bond0);
    free(cand);
    lattice_free(&L);
    return n;

oom:
    set_err(err, errlen, "out of memory building the network (W = %d, n_sub = %d)", W, n_sub);
fail:
    net_free(n);
    if (r)
        gsl_rng_free(r);
    free(node_of_key);
    free(mid0);
    free(seg_fil);
    free(seg_bond0);
    free(cand);
    lattice_free(&L);
    return NULL;
}
