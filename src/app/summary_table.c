/* summary_table.c - the point table of run and summary (summary_table.h): every cell formatted
 * first, then each column as wide as its widest cell, so that no value breaks the alignment. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "summary_table.h"

/* The columns, the parameters named as in the job file; point_id is what draw --point takes. */
enum {
    C_CAMPAIGN,
    C_POINT,
    C_W,
    C_Q,
    C_KAPPA,
    C_RHO_M,
    C_F0,
    C_MOTOR,
    C_SPAN,
    C_N_SUB,
    C_N,
    C_UNSTABLE,
    C_G,
    C_G_SE,
    C_G_G0,
    C_G_G0_SE,
    C_ADAPTIVE,
    N_COLS
};
enum { CELL = 136 };

static const char *const HEAD[N_COLS] = {
    "campaign", "point_id", "W",          "Q", "kappa", "rho_M", "f0",      "motor",   "motor_span",
    "n_sub",    "n",        "n_unstable", "G", "G_se",  "G_G0",  "G_G0_se", "adaptive"};

typedef struct {
    char c[N_COLS][CELL];
} table_row;

/* A measured value: %.4g in text (%.2g for a standard error), the shortest exact form in
 * CSV; NULL as "-" in text, empty in CSV. */
static void num(char *cell, int has, double x, int csv, int se)
{
    if (!has)
        snprintf(cell, CELL, "%s", csv ? "" : "-");
    else if (csv)
        canon_format_double(x, cell, CELL);
    else
        snprintf(cell, CELL, se ? "%.2g" : "%.4g", x);
}

static void fill(table_row *t, const store_point_row *r, int csv)
{
    /* the parameters exactly, as the job file gives them (0.00234035, not 0.00234) */
    snprintf(t->c[C_CAMPAIGN], CELL, "%s", r->campaign);
    snprintf(t->c[C_POINT], CELL, "%lld", r->point_id);
    snprintf(t->c[C_W], CELL, "%d", r->W);
    canon_format_double(r->Q, t->c[C_Q], CELL);
    canon_format_double(r->kappa, t->c[C_KAPPA], CELL);
    canon_format_double(r->rho_m, t->c[C_RHO_M], CELL);
    canon_format_double(r->f0, t->c[C_F0], CELL);
    snprintf(t->c[C_MOTOR], CELL, "%s", r->motor);
    snprintf(t->c[C_SPAN], CELL, "%s", r->motor_span);
    snprintf(t->c[C_N_SUB], CELL, "%d", r->n_sub);
    snprintf(t->c[C_N], CELL, "%d", r->n);
    snprintf(t->c[C_UNSTABLE], CELL, "%d", r->n_unstable);
    num(t->c[C_G], r->has_G, r->G, csv, 0);
    num(t->c[C_G_SE], r->has_G_se, r->G_se, csv, 1);
    num(t->c[C_G_G0], r->has_G_G0, r->G_G0, csv, 0);
    num(t->c[C_G_G0_SE], r->has_G_G0_se, r->G_G0_se, csv, 1);
    /* where the point stands under an adaptive rule (the column is shown only then) */
    char *ad = t->c[C_ADAPTIVE];
    if (r->ad.state && !csv && isfinite(r->ad.rse)) /* none below 2 values: as status, no (inf) */
        snprintf(ad, CELL, "%s (%.3g)", store_state_name(r->ad.state), r->ad.rse);
    else if (r->ad.state)
        snprintf(ad, CELL, "%s", store_state_name(r->ad.state));
    else
        snprintf(ad, CELL, "%s", csv ? "" : "-");
}

/* One line: text columns right-aligned (the names of the campaign, motor, span and state
 * left-aligned), two spaces apart; CSV fields comma-separated (names are [A-Za-z0-9_.-], never
 * quoted). */
static void line(FILE *f, const char *const *cells, const int *w, int first, int ncols, int csv)
{
    for (int k = first; k < ncols; k++) {
        if (csv)
            fprintf(f, "%s%s", k > first ? "," : "", cells[k]);
        else if (k == C_CAMPAIGN || k == C_MOTOR || k == C_SPAN || k == C_ADAPTIVE)
            fprintf(f, "%s%-*s", k > first ? "  " : "", k == ncols - 1 ? 0 : w[k], cells[k]);
        else
            fprintf(f, "%s%*s", k > first ? "  " : "", w[k], cells[k]);
    }
    fputc('\n', f);
}

int summary_table_print(FILE *f, store_rows *q, unsigned flags, int max_rows, const char *prog)
{
    int csv = (flags & TABLE_CSV) != 0, first = (flags & TABLE_CAMPAIGN) ? 0 : 1;
    table_row *t = NULL;
    int n = 0, cap = 0, unstable = 0, adaptive = 0, rc;
    char err[512];
    store_point_row r;
    while ((rc = store_run_summary_next(q, &r, err, sizeof err)) == 1) {
        unstable += r.n_unstable;
        adaptive |= r.ad.state != 0;
        if (max_rows > 0 && n >= max_rows) {
            n++;
            continue;
        }
        if (n == cap) {
            table_row *m = realloc(t, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *t);
            if (!m) {
                free(t);
                fprintf(stderr, "%s: out of memory for the table\n", prog);
                return -1;
            }
            t = m;
        }
        fill(&t[n++], &r, csv);
    }
    if (rc < 0) {
        free(t);
        fprintf(stderr, "%s: cannot summarize: %s\n", prog, err);
        return -1;
    }
    if (n == 0) {
        free(t);
        return 0;
    }
    int shown = max_rows > 0 && n > max_rows ? max_rows : n, w[N_COLS];
    for (int k = 0; k < N_COLS; k++) {
        w[k] = (int)strlen(HEAD[k]);
        for (int i = 0; i < shown; i++)
            if ((int)strlen(t[i].c[k]) > w[k])
                w[k] = (int)strlen(t[i].c[k]);
    }
    int ncols = adaptive ? N_COLS : N_COLS - 1;
    line(f, HEAD, w, first, ncols, csv);
    for (int i = 0; i < shown; i++) {
        const char *cells[N_COLS];
        for (int k = 0; k < N_COLS; k++)
            cells[k] = t[i].c[k];
        line(f, cells, w, first, ncols, csv);
    }
    free(t);
    if (!csv && n > shown)
        fprintf(f, "... and %d more points: motornet summary --db DB\n", n - shown);
    if (!csv && unstable > 0)
        fprintf(f,
                "%d realization%s unstable to shear (G < 0, column n_unstable) %s left out of "
                "the means\n",
                unstable, unstable == 1 ? "" : "s", unstable == 1 ? "is" : "are");
    return n;
}
