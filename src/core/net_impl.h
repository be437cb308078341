/* net_impl.h - what net.c and net_lattice.c share and nothing else sees: the lattice during
 * generation (phantoms, present segments) and its walks along filament lines. */
#ifndef MOTORNET_NET_IMPL_H
#define MOTORNET_NET_IMPL_H

#include "net.h"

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

int lattice_alloc(lattice *L, int W);
void lattice_free(lattice *L);

/* The node key a segment of direction d uses at vertex v. */
static inline int lattice_node_key(const lattice *L, int v, int d)
{
    return 2 * v + (L->phantom[v] == d);
}

/* Does some present segment of direction d start or end at v? */
static inline int lattice_touches(const lattice *L, int v, int d)
{
    return L->present[3 * v + d] || L->present[3 * L->pv[3 * v + d] + d];
}

/* A vertex is a crosslink while both its non-phantom directions still touch it. */
int lattice_is_crosslink(const lattice *L, int v);

/* One piece of a filament line: a maximal run of present segments of direction d. Segment t
 * (t = 0 .. rl - 1) runs from vertex line[(s0 + t) % len] to the next one; a ring (the whole
 * line intact) has rl = len vertices, an open run rl + 1. */
typedef struct {
    int d, len, ring, s0, rl;
} lattice_run;

/* The one walk over every filament piece of the lattice: direction by direction, each line
 * from its lowest vertex id, its runs in line order. A line's runs are computed when the walk
 * reaches it, so the caller may remove segments of the run it is given. */
typedef struct {
    int d, start, len, ring, nr, r;
} lattice_walk;

void lattice_walk_init(lattice *L, lattice_walk *w);
/* The next run, 1; 0 when every line of every direction has been walked. */
int lattice_walk_next(lattice *L, lattice_walk *w, lattice_run *run);

/* Vertex t of a run, and its segment id. */
static inline int lattice_run_vertex(const lattice *L, const lattice_run *r, int t)
{
    return L->line[(r->s0 + t) % r->len];
}

/* Number of filament pieces (intact rings included). */
int lattice_piece_count(lattice *L);

/* docs/MODEL.md's pruning to a fixpoint (ends beyond a piece's last crosslink, pieces with fewer
 * than two crosslinks), then every cluster but the largest. 0, or -1 out of memory. */
int lattice_prune(lattice *L, int n_sub);

/* Numbers the pieces (seg_fil[seg] = piece id, -1 for absent segments); returns their count. */
int lattice_piece_ids(lattice *L, int *seg_fil);

/* Frees a net's strand table (net_strand.c), leaving it empty: net_free and net_strands_find. */
void net_strands_clear(net *n);

#endif
