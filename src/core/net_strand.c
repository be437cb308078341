/* net_strand.c - strands (the run of one filament between two consecutive crosslinks of it,
 * docs/MODEL.md "Motor span") and what motors on them report: where a motor acts, its rest
 * lengths, the folded fraction overall and by length. Works on any net, built or by hand. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "net.h"
#include "net_impl.h"

void net_strands_clear(net *n)
{
    free(n->strand_ptr);
    free(n->strand_bonds);
    free(n->strand_i);
    free(n->strand_j);
    free(n->strand_nx);
    free(n->strand_ny);
    free(n->strand_len);
    n->strand_ptr = n->strand_bonds = n->strand_i = n->strand_j = NULL;
    n->strand_nx = n->strand_ny = n->strand_len = NULL;
    n->n_strands = 0;
}

/* Appends the strand that starts at bond b: along the successors until a crosslink, a
 * filament end or an already used bond (a ring without crosslinks closes on itself). */
static void strand_walk(net *n, const int *succ, unsigned char *used, int b, int *fill)
{
    int k = n->n_strands++, nb = 0, nx = 0, ny = 0;
    n->strand_ptr[k] = *fill;
    n->strand_i[k] = n->bond_a[b];
    for (;;) {
        used[b] = 1;
        n->strand_bonds[(*fill)++] = b;
        nb++;
        nx += n->bond_nx[b];
        ny += n->bond_ny[b];
        int next = succ[b];
        if (n->is_crosslink[n->bond_c[b]] || next < 0 || used[next])
            break;
        b = next;
    }
    n->strand_j[k] = n->bond_c[b];
    n->strand_nx[k] = nx;
    n->strand_ny[k] = ny;
    int ns = n->n_sub > 0 ? n->n_sub : 1;
    n->strand_len[k] = (nb + ns - 1) / ns;
    n->strand_ptr[k + 1] = *fill;
}

int net_strands_find(net *n)
{
    net_strands_clear(n);
    const int B = n->n_bonds;
    size_t nb1 = (size_t)B + 1;
    int *succ = malloc(nb1 * sizeof *succ);
    unsigned char *has_pred = calloc(nb1, 1), *used = calloc(nb1, 1);
    n->strand_ptr = malloc((nb1 + 1) * sizeof(int));
    n->strand_bonds = malloc(nb1 * sizeof(int));
    n->strand_i = malloc(nb1 * sizeof(int));
    n->strand_j = malloc(nb1 * sizeof(int));
    n->strand_nx = malloc(nb1 * sizeof(int));
    n->strand_ny = malloc(nb1 * sizeof(int));
    n->strand_len = malloc(nb1 * sizeof(int));
    if (!succ || !has_pred || !used || !n->strand_ptr || !n->strand_bonds || !n->strand_i ||
        !n->strand_j || !n->strand_nx || !n->strand_ny || !n->strand_len) {
        free(succ);
        free(has_pred);
        free(used);
        net_strands_clear(n);
        return -1;
    }
    for (int b = 0; b < B; b++)
        succ[b] = -1;
    for (int t = 0; t < n->n_tri; t++) {
        succ[n->tri_b1[t]] = n->tri_b2[t];
        has_pred[n->tri_b2[t]] = 1;
    }
    int fill = 0;
    n->strand_ptr[0] = 0;
    /* Strands start at a crosslink or a filament end, in bond order; what is left over are
     * rings without a crosslink, walked from their lowest bond. */
    for (int b = 0; b < B; b++)
        if (!has_pred[b] || n->is_crosslink[n->bond_a[b]])
            strand_walk(n, succ, used, b, &fill);
    for (int b = 0; b < B; b++)
        if (!used[b])
            strand_walk(n, succ, used, b, &fill);
    memset(n->n_strands_by_len, 0, sizeof n->n_strands_by_len);
    for (int k = 0; k < n->n_strands; k++)
        if (net_strand_is_candidate(n, k, MOTOR_SPAN_STRAND))
            n->n_strands_by_len[net_length_group(n->strand_len[k])]++;
    free(succ);
    free(has_pred);
    free(used);
    return 0;
}

int net_strand_is_candidate(const net *n, int k, motor_span span)
{
    int i = n->strand_i[k], j = n->strand_j[k];
    if (i == j || !n->is_crosslink[i] || !n->is_crosslink[j])
        return 0;
    return span == MOTOR_SPAN_STRAND || n->strand_len[k] == 1;
}

void net_motor_place(net *n, int m, int k)
{
    n->motor_strand[m] = k;
    n->motor_i[m] = n->strand_i[k];
    n->motor_j[m] = n->strand_j[k];
    n->motor_nx[m] = n->strand_nx[k];
    n->motor_ny[m] = n->strand_ny[k];
    n->motor_len[m] = n->strand_len[k];
    /* Restlength: the same contractile force f0 along the strand's contour, so each bond
     * loses f0 s / mu; with mu = 1 and s = l0 / n_sub written as today's f0 / n_sub (the
     * segment span's rests to the last bit). */
    if (n->motor == MOTOR_RESTLENGTH)
        for (int q = n->strand_ptr[k]; q < n->strand_ptr[k + 1]; q++)
            n->bond_rest[n->strand_bonds[q]] = n->s - n->f0 / n->n_sub;
}

int net_motor_folded(const net *n, const double *pos, double gamma, int m)
{
    double rx, ry;
    net_image_vector(n, pos, gamma, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m],
                     &rx, &ry);
    double lim = NET_FOLD_RATIO * n->motor_len[m];
    return rx * rx + ry * ry < lim * lim;
}

double net_folded_fraction(const net *n, const double *pos, double gamma)
{
    if (n->n_motors == 0)
        return 0.0;
    int folded = 0;
    for (int m = 0; m < n->n_motors; m++)
        folded += net_motor_folded(n, pos, gamma, m);
    return (double)folded / n->n_motors;
}

void net_folded_by_length(const net *n, const double *pos, double gamma,
                          double frac[NET_LENGTH_GROUPS], int count[NET_LENGTH_GROUPS])
{
    int c[NET_LENGTH_GROUPS] = {0}, f[NET_LENGTH_GROUPS] = {0};
    for (int m = 0; m < n->n_motors; m++) {
        int g = net_length_group(n->motor_len[m]);
        c[g]++;
        f[g] += net_motor_folded(n, pos, gamma, m);
    }
    for (int g = 0; g < NET_LENGTH_GROUPS; g++) {
        frac[g] = c[g] > 0 ? (double)f[g] / c[g] : NAN;
        if (count)
            count[g] = c[g];
    }
}

double net_motor_length_mean(const net *n)
{
    if (n->n_motors == 0)
        return NAN;
    long sum = 0;
    for (int m = 0; m < n->n_motors; m++)
        sum += n->motor_len[m];
    return (double)sum / n->n_motors;
}
