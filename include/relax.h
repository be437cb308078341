/* relax.h - minimizers behind one interface (GSL-style: a method is a small table of
 * function pointers, chosen by name). They see only a generic objective: a vector x of n
 * doubles, an energy with its gradient, and (optionally) a sparse Hessian. The stop rule is
 * max over 2-blocks (nodes) of |gradient| <= ftol; every run says why it stopped. */
#ifndef MOTORNET_RELAX_H
#define MOTORNET_RELAX_H

/* A symmetric sparse matrix in CSR form (full pattern), a view owned by the objective. */
typedef struct {
    int n, nnz;
    const int *row_ptr, *col;
    const double *val;
} relax_sparse;

typedef struct {
    int n; /* dimension: 2 * nodes */
    /* Returns the energy at x and fills grad (n). Must be deterministic. */
    double (*fdf)(void *ctx, const double *x, double *grad);
    /* Optional (NULL if absent): the Hessian at x, valid until the next call. 0 on success. */
    int (*hess)(void *ctx, const double *x, relax_sparse *out);
    void *ctx;
    /* Optional (NULL: hess): the Hessian of the model that the trust method steps on. It may
     * differ from hess where a term's exact second-order model cannot be trusted over a step
     * (a dipole motor's eps-cusp, objective.h); x_prev is the point of the previous call
     * (NULL at the first), so a term can tell whether it is still moving. Same pattern and
     * lifetime as hess. */
    int (*hess_model)(void *ctx, const double *x, const double *x_prev, relax_sparse *out);
    /* Optional (NULL: none): moves the trial point xt = x + p of a linear step onto the curved
     * valley it cuts across (objective.h: a folded hairpin turns about its weld instead of
     * stretching its bonds; near the end of a relaxation, the bonds a step turns keep the
     * length the linear step predicts); changes xt only to second order in p. max_force: the
     * max force at x (INFINITY: not near the end). */
    void (*retract)(void *ctx, const double *x, double *xt, double max_force);
} relax_problem;

typedef enum {
    RELAX_CONVERGED = 0, /* max force <= ftol */
    RELAX_CONTINUE,      /* internal: keep iterating */
    RELAX_MAX_ITER,      /* iteration cap reached */
    RELAX_TIMEOUT,       /* wall-time budget used up */
    RELAX_NO_PROGRESS,   /* line search / step cannot lower the energy any more */
    RELAX_NOT_FINITE,    /* energy or gradient became NaN or inf */
    RELAX_NO_MEMORY,
    RELAX_BAD_INPUT /* unknown method, or a method that needs a Hessian without one */
} relax_status;

typedef struct {
    double ftol;        /* absolute max force per node (mu) */
    int max_iter;       /* iteration cap (> 0) */
    double max_seconds; /* wall-time budget; <= 0 means none */
} relax_settings;

typedef struct {
    relax_status status;
    int iterations, evaluations;
    double energy, max_force;
} relax_report;

typedef struct {
    const char *name;
    /* Runs the method from x (overwritten by the result); fills the report. */
    relax_status (*run)(const relax_problem *p, const relax_settings *s, double *x,
                        relax_report *r);
    int default_max_iter; /* the iteration cap to use when the caller has none */
} relax_method;

/* The methods by name ("cg", "fire", ...); NULL if unknown. */
const relax_method *relax_method_find(const char *name);
/* A comma-separated list of the known names, for help texts and errors. */
const char *relax_method_names(void);

/* Finds the method, runs it, and guarantees a report (status RELAX_BAD_INPUT for an unknown
 * name). Returns the status. */
relax_status relax_run(const char *method, const relax_problem *p, const relax_settings *s,
                       double *x, relax_report *r);

/* Moves x downhill along v, a direction of negative curvature at a converged saddle
 * (measure_negative_mode), so that a relaxation from there cannot return to it: trial points
 * x + a v (v scaled to a largest node displacement of 1 and turned downhill) for a = a0,
 * 2 a0, ... up to a_max, bent like trust's (p->retract and the rigid turn of a floppy piece,
 * relax_rigid.c), while the energy does not rise; x takes the lowest. Returns 1 if that lies
 * below f(x) by more than the energy's rounding, 0 if not or if a0 <= 0 (x unchanged), -1 on
 * allocation failure (x unchanged). relax_mode.c. */
int relax_mode_descend(const relax_problem *p, double *x, const double *v, double a0,
                       double a_max);

/* The convergence predicate shared by all methods. */
static inline relax_status relax_test_force(double max_force, double ftol)
{
    return max_force <= ftol ? RELAX_CONVERGED : RELAX_CONTINUE;
}

/* Max over 2-blocks of the Euclidean norm of g (n even). */
double relax_max_force(int n, const double *g);

/* Stable name of a status ("converged", "max_iter", "timeout", ...). */
const char *relax_status_name(relax_status s);

#endif
