/* motor_check.c - the motors of a point against its networks' candidates (motor_check.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "motor_check.h"
#include "names.h"
#include "net.h"

int motor_check(const realize_params *p, uint64_t seed, int *want, int *have, char *err,
                size_t errlen)
{
    net_params np = p->net;
    np.rho_m = 0;
    np.seed = seed;
    net *n = net_build(&np, err, errlen);
    if (!n)
        return -1;
    *have = n->n_motor_candidates;
    *want = (int)lround(p->net.rho_m * net_area(n));
    net_free(n);
    return *want > *have;
}

int motor_check_deterministic(const realize_params *p, uint64_t seed)
{
    char err[256];
    realize_params q = *p;
    q.net.seed = seed;
    if (realize_params_check(&q, err, sizeof err) != 0)
        return 1;
    int want, have;
    return motor_check(p, seed, &want, &have, err, sizeof err) == 1;
}

/* The lattice vertices validate builds at most (about 2 us each: 4 CPU s); past them the
 * motors of the further realizations are left to run's first attempt. */
#define CHECK_BUDGET 2e6

/* The fewest candidates over the realizations of the points like j->points[i] (same W, Q,
 * n_sub), and the realization that has them; the first one always, the others while *budget
 * (lattice vertices) lasts (*cut set if some were left out). -1 after printing a build
 * error. */
static int fewest_candidates(const job *j, int i, int *have, int *at_idx, uint64_t *at_seed,
                             double *budget, int *cut)
{
    const realize_params *p = &j->points[i].p;
    double cost = (double)p->net.W * p->net.W;
    *have = -1;
    for (int idx = 0; idx < j->realizations; idx++) {
        if (idx > 0 && *budget < cost) {
            *cut = 1;
            break;
        }
        *budget -= cost;
        uint64_t seed = canon_seed(j->seed, p->net.W, p->net.Q, idx);
        int want, h;
        char err[512];
        if (motor_check(p, seed, &want, &h, err, sizeof err) < 0) {
            fprintf(stderr, "%s: realization %d of W = %d, Q = %g: %s\n", j->file, idx, p->net.W,
                    p->net.Q, err);
            return -1;
        }
        if (*have < 0 || h < *have)
            *have = h, *at_idx = idx, *at_seed = seed;
    }
    return 0;
}

int motor_check_job(const job *j)
{
    int bad = 0, cut = 0;
    double budget = CHECK_BUDGET;
    /* done[i]: point i's (W, Q, n_sub) already checked, as part of an earlier point's */
    char *done = calloc((size_t)j->n_points, 1);
    if (!done) {
        fprintf(stderr, "%s: out of memory\n", j->file);
        return -1;
    }
    for (int i = 0; i < j->n_points && bad >= 0; i++) {
        const net_params *a = &j->points[i].p.net;
        if (done[i] || a->rho_m <= 0)
            continue;
        int have, idx;
        uint64_t seed;
        if (fewest_candidates(j, i, &have, &idx, &seed, &budget, &cut)) {
            bad = -1;
            break;
        }
        double area = (double)a->W * a->W * sqrt(3.0) / 2; /* net_area of a W x W lattice */
        for (int k = i; k < j->n_points; k++) {
            const job_point *pk = &j->points[k];
            const net_params *b = &pk->p.net;
            if (b->W != a->W || b->Q != a->Q || b->n_sub != a->n_sub || b->span != a->span)
                continue;
            done[k] = 1;
            int want = (int)lround(b->rho_m * area);
            if (want <= have)
                continue;
            /* one message per rho_M value of the group: the first point that has it */
            int seen = 0;
            for (int m = i; m < k && !seen; m++)
                seen = done[m] && j->points[m].p.net.W == b->W && j->points[m].p.net.Q == b->Q &&
                       j->points[m].p.net.n_sub == b->n_sub && j->points[m].p.net.span == b->span &&
                       j->points[m].p.net.rho_m == b->rho_m;
            if (seen)
                continue;
            fprintf(stderr,
                    "%s:%d:%d: rho_M = %g asks for %d motors (motor_span: %s) but realization "
                    "%d (seed %llu) of W = %d, Q = %g has only %d %s: at most rho_M = %.4g "
                    "fits every realization of that span\n",
                    j->file, pk->rho_line, pk->rho_col, b->rho_m, want, span_name(b->span), idx,
                    (unsigned long long)seed, b->W, b->Q, have,
                    b->span == MOTOR_SPAN_STRAND ? "strands (motor candidates)"
                                                 : "segments between two crosslinks",
                    have / area);
            bad++;
        }
    }
    free(done);
    if (cut && bad == 0)
        printf("motors: checked on the first realizations of each network only (more than %.0f "
               "lattice vertices to build); run fails any other misfit at its first attempt\n",
               CHECK_BUDGET);
    return bad;
}
