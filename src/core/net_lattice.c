/* net_lattice.c - the lattice during generation (net_impl.h): neighbours, crosslink rules,
 * the one walk along filament lines, pruning to a fixpoint and the largest cluster
 * (docs/MODEL.md "Crosslinks, phantoms, dilution"). No RNG here: net.c draws the lattice. */
#include <stdlib.h>
#include <string.h>

#include "net_impl.h"

void lattice_free(lattice *L)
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

int lattice_alloc(lattice *L, int W)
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

int lattice_is_crosslink(const lattice *L, int v)
{
    for (int d = 0; d < 3; d++)
        if (d != L->phantom[v] && !lattice_touches(L, v, d))
            return 0;
    return 1;
}

/* Is v a crosslink of the filament of direction d through it? (Not if d is its phantom.) */
static int crosslink_on(const lattice *L, int v, int d)
{
    return L->phantom[v] != d && lattice_is_crosslink(L, v);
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

void lattice_walk_init(lattice *L, lattice_walk *w)
{
    memset(w, 0, sizeof *w);
    memset(L->visited, 0, (size_t)L->V);
}

int lattice_walk_next(lattice *L, lattice_walk *w, lattice_run *run)
{
    while (w->r == w->nr) {
        if (w->d == 3)
            return 0;
        if (w->start == L->V) {
            w->d++;
            w->start = 0;
            memset(L->visited, 0, (size_t)L->V);
            continue;
        }
        int v = w->start++;
        if (L->visited[v])
            continue;
        w->len = line_collect(L, w->d, v);
        w->nr = line_runs(L, w->d, w->len, &w->ring);
        w->r = 0;
    }
    run->d = w->d;
    run->len = w->len;
    run->ring = w->ring;
    run->s0 = L->run_start[w->r];
    run->rl = L->run_len[w->r];
    w->r++;
    return 1;
}

int lattice_piece_count(lattice *L)
{
    lattice_walk w;
    lattice_run run;
    int n_pieces = 0;
    lattice_walk_init(L, &w);
    while (lattice_walk_next(L, &w, &run))
        n_pieces++;
    return n_pieces;
}

int lattice_piece_ids(lattice *L, int *seg_fil)
{
    lattice_walk w;
    lattice_run run;
    int id = 0;
    for (int k = 0; k < 3 * L->V; k++)
        seg_fil[k] = -1;
    lattice_walk_init(L, &w);
    for (; lattice_walk_next(L, &w, &run); id++)
        for (int t = 0; t < run.rl; t++)
            seg_fil[3 * lattice_run_vertex(L, &run, t) + run.d] = id;
    return id;
}

/* One pass of docs/MODEL.md's pruning over every line: segments beyond a piece's first and last
 * crosslink go, pieces (and intact rings) with fewer than two crosslinks go. Returns how many
 * segments were removed; the caller repeats until 0, because removals change crosslinks. */
static int prune_sweep(lattice *L)
{
    lattice_walk w;
    lattice_run run;
    int removed = 0;
    lattice_walk_init(L, &w);
    while (lattice_walk_next(L, &w, &run)) {
        const int d = run.d, rl = run.rl;
        int nvert = run.ring ? rl : rl + 1, first = -1, last = -1, nxl = 0;
        for (int t = 0; t < nvert; t++)
            if (crosslink_on(L, lattice_run_vertex(L, &run, t), d)) {
                if (first < 0)
                    first = t;
                last = t;
                nxl++;
            }
        if (run.ring && nxl >= 2)
            continue; /* a closed ring has no ends to trim */
        for (int t = 0; t < rl; t++) {
            /* Segment t joins vertices t and t + 1: kept only between two crosslinks. */
            int keep = nxl >= 2 && t >= first && t < last;
            int seg = 3 * lattice_run_vertex(L, &run, t) + d;
            if (!keep && L->present[seg]) {
                L->present[seg] = 0;
                removed++;
            }
        }
    }
    return removed;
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
            int a = lattice_node_key(L, v, d), c = lattice_node_key(L, L->nb[3 * v + d], d);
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
                size[uf_find(parent, lattice_node_key(L, v, d))] += n_sub - 1;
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
            if (L->present[3 * v + d] && uf_find(parent, lattice_node_key(L, v, d)) != best)
                L->present[3 * v + d] = 0;
    free(parent);
    free(size);
    free(used);
    return 0;
}

int lattice_prune(lattice *L, int n_sub)
{
    while (prune_sweep(L) > 0)
        ;
    return keep_largest_cluster(L, n_sub);
}
