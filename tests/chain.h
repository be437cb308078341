/* chain.h - a straight chain of bonds built by hand, for the tests of terms and retractions on
 * one filament (test_energy.c, test_relax_trust.c): nb bonds of length s along x from (x0, y0),
 * each of rest length s, with its bending triples and room for one motor (n_motors 1, between
 * the chain's ends, f0 0: the caller sets what it tests), in a box far larger than the chain. */
#ifndef MOTORNET_CHAIN_H
#define MOTORNET_CHAIN_H

#include "net.h"

static inline net *chain_straight(int nb, double s, double x0, double y0)
{
    net *n = net_alloc(nb + 1, nb, nb - 1, 1);
    if (!n)
        return NULL;
    n->Lx = n->Ly = 100;
    n->mu = 1;
    n->s = s;
    n->motor = MOTOR_DIPOLE;
    n->motor_eps = 1e-4;
    for (int i = 0; i <= nb; i++) {
        n->pos0[2 * i] = x0 + s * i;
        n->pos0[2 * i + 1] = y0;
    }
    for (int b = 0; b < nb; b++) {
        n->bond_a[b] = b;
        n->bond_c[b] = b + 1;
        n->bond_rest[b] = s;
    }
    for (int t = 0; t < nb - 1; t++) {
        n->tri_b1[t] = t;
        n->tri_b2[t] = t + 1;
    }
    n->motor_i[0] = 0;
    n->motor_j[0] = nb;
    return n;
}

#endif
