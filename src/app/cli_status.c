/* cli_status.c - `motornet status [--db FILE] [CAMPAIGN]`: per campaign the realizations
 * total, done, failed, pending and running, the slowest points, and whether a runner is
 * writing the store. Reads only; safe while a run writes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "store.h"

static const char STATUS_USAGE[] = "motornet status [--db FILE] [CAMPAIGN]";

enum { N_SLOW = 3 };

typedef struct {
    double wall;
    char desc[160];
} slow_point;

/* A point of an adaptive campaign: n, its relative standard error and state. */
typedef struct {
    int n, done, state;
    double rse;
    char desc[160];
} adaptive_point;

/* One campaign's sums over its points and its N_SLOW slowest points (and, adaptive, every
 * point's state). */
typedef struct {
    long long id, tot[5], unstable;
    char name[128], created[40];
    slow_point slow[N_SLOW];
    int n_slow;
    job_rule rule;
    adaptive_point *ap;
    int n_ap, cap_ap, n_state[STORE_FAILING + 1];
} campaign_sum;

static void print_adaptive(const campaign_sum *cs)
{
    const job_rule *r = &cs->rule;
    char until[128];
    job_rule_until(r, until, sizeof until);
    printf("  adaptive: %d..%d realizations per point in batches of %d, until %s\n", r->min,
           r->max, r->batch, until);
    printf("  points: %d met the rule, %d reached max, %d sampling, %d batch due (the next "
           "run adds it)\n",
           cs->n_state[STORE_MET], cs->n_state[STORE_MAX_REACHED], cs->n_state[STORE_SAMPLING],
           cs->n_state[STORE_BATCH_DUE]);
    if (cs->n_state[STORE_FAILING])
        printf("  %d failing: more than half of their realizations failed, so no batch is added "
               "(why: the error of their failed rows; a point grows again once retries turn "
               "failures into results: run --max-attempts N, or --retry-failed for those that "
               "repeat)\n",
               cs->n_state[STORE_FAILING]);
    printf("  %6s  %4s  %-9s  %-11s  %s\n", "n", "done", "rel. s.e.", "state", "point");
    for (int i = 0; i < cs->n_ap; i++) {
        const adaptive_point *a = &cs->ap[i];
        char rse[24] = "-";
        if (isfinite(a->rse))
            snprintf(rse, sizeof rse, "%.3g", a->rse);
        printf("  %6d  %4d  %-9s  %-11s  %s\n", a->n, a->done, rse, store_state_name(a->state),
               a->desc);
    }
}

static void print_campaign(const campaign_sum *cs)
{
    printf("campaign '%s' (created %s): %lld realizations: %lld done, %lld failed, "
           "%lld pending, %lld running\n",
           cs->name, cs->created, cs->tot[0], cs->tot[1], cs->tot[2], cs->tot[3], cs->tot[4]);
    if (cs->unstable)
        printf("  %lld done realizations are unstable to shear (G < 0): left out of the point "
               "means (point_summary.n_unstable)\n",
               cs->unstable);
    if (cs->rule.adaptive)
        print_adaptive(cs);
    if (cs->n_slow)
        printf("  slowest points (mean wall time of a done realization):\n");
    for (int i = 0; i < cs->n_slow; i++)
        printf("  %9.3f s  %s\n", cs->slow[i].wall, cs->slow[i].desc);
}

/* An adaptive point's line. Returns -1 out of memory. */
static int add_adaptive(campaign_sum *cs, const store_status_row *r, const char *desc)
{
    if (cs->n_ap == cs->cap_ap) {
        int cap = cs->cap_ap ? 2 * cs->cap_ap : 16;
        adaptive_point *p = realloc(cs->ap, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        cs->ap = p, cs->cap_ap = cap;
    }
    adaptive_point *a = &cs->ap[cs->n_ap++];
    a->n = r->ad.n;
    a->done = r->ad.done;
    a->state = r->ad.state;
    a->rse = r->ad.rse;
    snprintf(a->desc, sizeof a->desc, "%s", desc);
    cs->n_state[r->ad.state]++;
    return 0;
}

/* Adds one point's row to its campaign's sums, keeping the slowest points in order. */
static int add_point(campaign_sum *cs, const store_status_row *r)
{
    for (int k = 0; k < 5; k++)
        cs->tot[k] += r->count[k];
    cs->unstable += r->unstable;
    slow_point sp;
    /* the job file's names; point_id is what draw --db --point takes */
    snprintf(sp.desc, sizeof sp.desc,
             "W=%d Q=%g kappa=%g rho_M=%g f0=%g motor=%s motor_span=%s n_sub=%d point_id=%lld",
             r->W, r->Q, r->kappa, r->rho_m, r->f0, r->motor, r->motor_span, r->n_sub, r->point_id);
    if (r->ad.state && add_adaptive(cs, r, sp.desc))
        return -1;
    if (!r->has_wall)
        return 0;
    sp.wall = r->wall;
    int at = cs->n_slow;
    while (at > 0 && cs->slow[at - 1].wall < sp.wall)
        at--;
    if (at < N_SLOW) {
        int last = cs->n_slow < N_SLOW ? cs->n_slow : N_SLOW - 1;
        memmove(&cs->slow[at + 1], &cs->slow[at], (size_t)(last - at) * sizeof cs->slow[0]);
        cs->slow[at] = sp;
        if (cs->n_slow < N_SLOW)
            cs->n_slow++;
    }
    return 0;
}

/* Prints every campaign of the query (one row per point, campaign by campaign). Returns how
 * many. */
static int print_campaigns(store_rows *q, const char *db)
{
    campaign_sum cs;
    int n_campaigns = 0;
    char err[512];
    memset(&cs, 0, sizeof cs);
    cs.id = -1;
    for (;;) {
        store_status_row r;
        int step = store_status_next(q, &r, err, sizeof err);
        long long id = step == 1 ? r.campaign_id : -2;
        if (id != cs.id && cs.id != -1) {
            print_campaign(&cs);
            n_campaigns++;
        }
        if (step != 1) {
            if (step < 0)
                cli_error("status", "%s: %s", db, err);
            break;
        }
        if (id != cs.id) {
            free(cs.ap);
            memset(&cs, 0, sizeof cs);
            cs.id = id;
            snprintf(cs.name, sizeof cs.name, "%s", r.name);
            snprintf(cs.created, sizeof cs.created, "%s", r.created);
            cs.rule = r.rule;
        }
        if (add_point(&cs, &r)) {
            cli_error("status", "out of memory");
            break;
        }
    }
    free(cs.ap);
    return n_campaigns;
}

int cmd_status(int argc, char **argv)
{
    const char *db = CLI_DEFAULT_DB;
    const opt o[] = {
        {"--db", OPT_TEXT, &db, "the SQLite store", "FILE", CLI_DEFAULT_DB},
    };
    const int n_o = 1;
    const char *pos[1] = {NULL};
    int n_pos, rc = opts_parse_args("status", o, n_o, argc, argv, pos, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(stdout, STATUS_USAGE,
                        "Per campaign (or only CAMPAIGN): realizations total, done, failed, "
                        "pending,\nrunning, and the slowest points. Reads only; safe while a run "
                        "writes.",
                        o, n_o);
        return 0;
    }
    if (rc)
        return 2;
    store *s;
    if ((rc = cli_store_open("status", db, STORE_READ_CURRENT, &s)))
        return rc;
    char err[1024];
    store_rows *q;
    if (store_status(s, pos[0], &q, err, sizeof err)) {
        cli_error("status", "%s: %s", db, err);
        store_close(s);
        return 1;
    }
    int n_campaigns = print_campaigns(q, db);
    store_rows_close(q);
    store_close(s);
    if (!n_campaigns) {
        if (pos[0])
            cli_error("status", "%s: no campaign named '%s'", db, pos[0]);
        else
            printf("%s: no campaigns yet\n", db);
        return pos[0] ? 1 : 0;
    }
    long pid = store_runner_pid(db);
    if (pid)
        printf("runner: pid %ld is writing this database\n", pid);
    else
        printf("runner: none (rows left 'running' are taken back by the next run)\n");
    return 0;
}
