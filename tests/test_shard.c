/* test_shard.c - the partition of a campaign into shards (shard.h): --shard parsing, every
 * realization in exactly one shard for many (N, grid) pairs (by the function and by the
 * store's claims), stability when an axis value, a point or realizations are added, and the
 * balance of the estimated cost (exact when N divides the realizations; measured otherwise,
 * against plain hashing of each realization). */
#include "job_checks.h"

#include <string.h>
#include <unistd.h>

#include "shard.h"
#include "store.h"

static void test_parse(void **state)
{
    (void)state;
    int s = -1, n = -1;
    char err[256];
    assert_int_equal(shard_parse("1/4", &s, &n, err, sizeof err), 0);
    assert_int_equal(s, 0);
    assert_int_equal(n, 4);
    assert_int_equal(shard_parse("4/4", &s, &n, err, sizeof err), 0);
    assert_int_equal(s, 3);
    assert_int_equal(shard_parse("1/1", &s, &n, err, sizeof err), 0);
    assert_int_equal(s, 0);
    assert_int_equal(n, 1);
    const char *bad[] = {"0/4", "5/4", "a/4", "4", "1/0", "1/", "/4", "-1/4", "1/4x", "1/100001",
                         "", "1//4", " 1/4"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        if (shard_parse(bad[i], &s, &n, err, sizeof err) != -1) {
            print_error("'%s' accepted\n", bad[i]);
            fail();
        }
        assert_non_null(strstr(err, "--shard"));
    }
    shard_parse("0/4", &s, &n, err, sizeof err);
    assert_non_null(strstr(err, "counted from 1"));
    shard_parse("x", &s, &n, err, sizeof err);
    assert_string_equal(err, "--shard needs I/N (shard I of N, counted from 1: 1/4 .. 4/4), got 'x'");
}

static const char *grids[] = {
    "W: 8\nrealizations: 1\n",
    "W: 8\nkappa: [1e-3, 1e-2, 1e-1]\nrealizations: 5\n",
    "W: [8, 10]\nkappa: {logspace: [1e-4, 1e-1, 4]}\nrho_M: [0, 0.1]\nf0: [0, 0.01, 0.02]\n"
    "realizations: 7\n",
    "W: 8\nQ: [0.1, 0.2, 0.3]\nf0: {linspace: [0, 0.05, 11]}\nrho_M: 0.05\nrealizations: 3\n",
    "W: [8, 16, 32]\nkappa: [1e-3, 1e-2]\nrho_M: [0, 0.061]\nf0: [0, 0.01]\nzip: [[rho_M, f0]]\n"
    "measure: [linear, ramp]\nrealizations: 16\n",
};
#define N_GRIDS (int)(sizeof grids / sizeof grids[0])
static const int nshards[] = {1, 2, 3, 4, 5, 7, 8, 16, 33, 64, 1000};
#define N_NS (int)(sizeof nshards / sizeof nshards[0])

/* By the function: every (point, idx) lands in one shard in range; with N <= R every shard
 * gets floor(R/N) or ceil(R/N) realizations of every point. */
static void test_cover_function(void **state)
{
    (void)state;
    for (int g = 0; g < N_GRIDS; g++) {
        job *j = load(grids[g]);
        for (int k = 0; k < N_NS; k++) {
            int N = nshards[k], R = j->realizations;
            int *per = calloc((size_t)N, sizeof *per);
            long long total = 0;
            for (int p = 0; p < j->n_points; p++) {
                memset(per, 0, (size_t)N * sizeof *per);
                for (int i = 0; i < R; i++) {
                    int s = shard_of(j->points[p].hash, i, N);
                    assert_true(s >= 0 && s < N);
                    per[s]++;
                    total++;
                }
                for (int s = 0; s < N; s++)
                    assert_true(per[s] == R / N || per[s] == R / N + (R % N != 0));
            }
            assert_int_equal(total, job_total(j));
            free(per);
        }
        job_free(j);
    }
}

/* By the store: claiming everything of each shard in turn (store_run_shard's SQL) claims every
 * realization exactly once, each in the shard shard_of names, and the counts add up. */
static void test_cover_store(void **state)
{
    (void)state;
    char dir[] = "/tmp/motornet_test_shard_XXXXXX";
    assert_non_null(mkdtemp(dir));
    static const int ns[] = {1, 3, 4, 7, 40};
    for (int g = 0; g < N_GRIDS; g++) {
        job *j = load(grids[g]);
        for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            int N = ns[k];
            char path[128], err[512];
            snprintf(path, sizeof path, "%s/g%d_n%d.db", dir, g, N);
            store *s = NULL;
            assert_int_equal(store_open(path, STORE_READWRITE, &s, err, sizeof err), 0);
            int64_t *ids = malloc((size_t)j->n_points * sizeof *ids);
            store_added a;
            assert_int_equal(store_add_campaign(s, j, "test", &a, ids, err, sizeof err), 0);
            long long total = job_total(j), seen = 0;
            char *claimed = calloc((size_t)total, 1);
            for (int sh = 0; sh < N; sh++) {
                assert_int_equal(store_run_begin(s, j, ids, err, sizeof err), 0);
                if (N > 1)
                    assert_int_equal(store_run_shard(s, j, sh, N, err, sizeof err), 0);
                store_counts c;
                assert_int_equal(store_run_counts(s, 3, &c, err, sizeof err), 0);
                long long n_sh = 0;
                store_task t;
                int rc;
                while ((rc = store_claim(s, 3, "test", &t, err, sizeof err)) == 1) {
                    long long key = (long long)t.point_index * j->realizations + t.idx;
                    assert_int_equal(claimed[key], 0);
                    claimed[key] = 1;
                    assert_int_equal(shard_of(j->points[t.point_index].hash, t.idx, N), sh);
                    n_sh++;
                }
                assert_int_equal(rc, 0);
                assert_int_equal(c.total, n_sh);
                assert_int_equal(c.pending, n_sh);
                seen += n_sh;
            }
            assert_int_equal(seen, total);
            free(claimed);
            free(ids);
            store_close(s);
        }
        job_free(j);
    }
    char cmd[160];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* A shard's claims start at the previous claim's idx (store_run.c's claim floor); a row given back
 * below it is still claimed again, first. */
static void test_claim_floor(void **state)
{
    (void)state;
    char dir[] = "/tmp/motornet_test_shard_XXXXXX", path[128], err[512];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/f.db", dir);
    job *j = load("W: 8\nkappa: [1e-3, 1e-2, 1e-1]\nrealizations: 12\n");
    store *s = NULL;
    assert_int_equal(store_open(path, STORE_READWRITE, &s, err, sizeof err), 0);
    int64_t ids[3];
    store_added a;
    assert_int_equal(store_add_campaign(s, j, "test", &a, ids, err, sizeof err), 0);
    assert_int_equal(store_run_begin(s, j, ids, err, sizeof err), 0);
    assert_int_equal(store_run_shard(s, j, 1, 3, err, sizeof err), 0);
    store_task t[12], u;
    for (int k = 0; k < 12; k++) {
        assert_int_equal(store_claim(s, 3, "test", &t[k], err, sizeof err), 1);
        if (k)
            assert_true(t[k].idx >= t[k - 1].idx);
    }
    assert_int_equal(store_claim(s, 3, "test", &u, err, sizeof err), 0);
    assert_int_equal(store_release(s, &t[0], err, sizeof err), 0);
    assert_int_equal(store_release(s, &t[5], err, sizeof err), 0);
    assert_int_equal(store_claim(s, 3, "test", &u, err, sizeof err), 1);
    assert_int_equal(u.realization_id, t[0].realization_id);
    assert_int_equal(store_claim(s, 3, "test", &u, err, sizeof err), 1);
    assert_int_equal(u.realization_id, t[5].realization_id);
    assert_int_equal(store_claim(s, 3, "test", &u, err, sizeof err), 0);
    store_close(s);
    job_free(j);
    char cmd[160];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* Finds the point of b with a's hash (-1 if none). */
static int find_point(const job *b, const char *hash)
{
    for (int i = 0; i < b->n_points; i++)
        if (!strcmp(b->points[i].hash, hash))
            return i;
    return -1;
}

/* Growing the grid (an axis value at the end, one in the middle, a new axis list, more
 * realizations) moves no realization that was assigned already. */
static void test_stable(void **state)
{
    (void)state;
    static const char *pairs[][2] = {
        {"W: 8\nkappa: [1e-3, 1e-2]\nf0: [0, 0.01]\nrho_M: 0.1\nrealizations: 5\n",
         "W: 8\nkappa: [1e-3, 1e-2, 1e-1]\nf0: [0, 0.01]\nrho_M: 0.1\nrealizations: 5\n"},
        {"W: 8\nkappa: [1e-3, 1e-2]\nf0: [0, 0.02]\nrho_M: 0.1\nrealizations: 5\n",
         "W: 8\nkappa: [1e-3, 1e-2]\nf0: [0, 0.01, 0.02]\nrho_M: 0.1\nrealizations: 5\n"},
        {"W: 8\nkappa: [1e-3, 1e-2]\nrealizations: 4\n",
         "W: [8, 10]\nkappa: [1e-3, 1e-2]\nrealizations: 9\n"},
        {"W: [8, 16]\nkappa: {logspace: [1e-4, 1e-1, 4]}\nrealizations: 3\n",
         "W: [8, 16]\nkappa: {logspace: [1e-4, 1e-1, 7]}\nrealizations: 3\n"},
    };
    for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
        job *a = load(pairs[k][0]), *b = load(pairs[k][1]);
        assert_true(job_total(b) > job_total(a));
        int kept = 0;
        for (int n = 0; n < N_NS; n++) {
            int N = nshards[n];
            for (int p = 0; p < a->n_points; p++) {
                int q = find_point(b, a->points[p].hash);
                assert_true(q >= 0); /* the old points are all in the new grid */
                for (int i = 0; i < a->realizations; i++) {
                    assert_int_equal(shard_of(a->points[p].hash, i, N),
                                     shard_of(b->points[q].hash, i, N));
                    kept++;
                }
            }
        }
        assert_int_equal(kept, N_NS * job_total(a));
        job_free(a);
        job_free(b);
    }
}

/* Max / mean of the estimated shard cost when every realization is hashed on its own (the
 * plain scheme the stripe is compared with). */
static double hashed_imbalance(const job *j, int N)
{
    double *c = calloc((size_t)N, sizeof *c), tot = 0, max = 0;
    for (int p = 0; p < j->n_points; p++)
        for (int i = 0; i < j->realizations; i++) {
            char t[64];
            snprintf(t, sizeof t, "%s;%d", j->points[p].hash, i);
            char h[17];
            snprintf(h, sizeof h, "%016llx", (unsigned long long)canon_fnv1a64(t, strlen(t)));
            double e = shard_cost_estimate(&j->points[p].p);
            c[shard_offset(h, N)] += e;
            tot += e;
        }
    for (int s = 0; s < N; s++)
        max = c[s] > max ? c[s] : max;
    free(c);
    return max / (tot / N);
}

/* The cost model against the CPU seconds per realization it was calibrated on (include/shard.h:
 * `sh tools/cost_calibrate.sh`, the default relaxer, this machine; the values are
 * build/bench/cost.tsv's): within 2.2x each, the ramps included. The dipole W = 16 mean is the
 * farthest (0.47x): one of its 16 networks takes 5000 iterations. */
static void test_cost_measured(void **state)
{
    (void)state;
#define MOTORS "kappa: 1e-3\nrho_M: 0.061\nf0: 0.02\nrealizations: 1\n"
#define RAMP "measure: [linear, ramp]\nramp: {min: 0.001, max: 1, steps: 20}\n"
    static const struct {
        const char *yaml;
        double measured;
    } cases[] = {
        {"W: 16\nkappa: 1e-3\nf0: 0\nrealizations: 1\n", 0.0375},
        {"W: 24\nkappa: 1e-3\nf0: 0\nrealizations: 1\n", 0.095},
        {"W: 32\nkappa: 1e-3\nf0: 0\nrealizations: 1\n", 0.2988},
        {"W: 48\nkappa: 1e-3\nf0: 0\nrealizations: 1\n", 1.0925},
        {"W: 16\nmotor_span: segment\n" MOTORS, 0.5613},
        {"W: 24\nmotor_span: segment\n" MOTORS, 0.5188},
        {"W: 32\nmotor_span: segment\n" MOTORS, 1.6125},
        {"W: 16\nmotor_span: strand\n" MOTORS, 0.5294},
        {"W: 24\nmotor_span: strand\n" MOTORS, 1.2512},
        {"W: 32\nmotor_span: strand\n" MOTORS, 5.7962},
        {"W: 16\nkappa: 1e-3\nf0: 0\nrealizations: 1\n" RAMP, 0.8969},
        {"W: 16\nmotor_span: segment\n" MOTORS RAMP, 1.5687},
        {"W: 16\nkappa: 1e-3\nf0: 0\nrealizations: 1\nmeasure: [linear, nonaffine]\n", 0.0413},
    };
#undef MOTORS
#undef RAMP
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        job *j = load(cases[k].yaml);
        double e = shard_cost_estimate(&j->points[0].p), r = e / cases[k].measured;
        printf("  case %zu: estimated %.3f s, measured %.3f s (x%.2f)\n", k, e, cases[k].measured,
               r);
        assert_true(r > 1 / 2.2 && r < 2.2);
        job_free(j);
    }
}

static void test_balance(void **state)
{
    (void)state;
    /* W, motors above and below the buckling load, ramps: costs over three decades (the span
     * named, so that the costs and hashes are those of docs/CLUSTER.md's table whatever the
     * default span) */
    job *j = load("W: [8, 16, 32]\nkappa: {logspace: [1e-4, 1e-1, 7]}\nrho_M: [0, 0.061]\n"
                  "f0: {linspace: [0, 0.04, 5]}\nmotor_span: segment\nmeasure: [linear, ramp]\n"
                  "realizations: 24\n");
    double cost[64];
    static const int exact[] = {1, 2, 3, 4, 6, 8, 12, 24};
    for (size_t k = 0; k < sizeof exact / sizeof exact[0]; k++)
        assert_rel(shard_costs(j, exact[k], cost), 1.0, 1e-12);
    printf("grid of %d points x %d realizations (estimated cost per realization %.3g .. %.3g s)\n",
           j->n_points, j->realizations, shard_cost_estimate(&j->points[0].p),
           shard_cost_estimate(&j->points[j->n_points - 1].p));
    static const int other[] = {5, 7, 16, 32, 64};
    for (size_t k = 0; k < sizeof other / sizeof other[0]; k++) {
        double st = shard_costs(j, other[k], cost), hs = hashed_imbalance(j, other[k]);
        printf("  N = %2d: imbalance (slowest / mean) stripe %.3f, per-realization hash %.3f\n",
               other[k], st, hs);
        assert_true(st >= 1.0);
        /* N <= R: every shard has floor(R/N) of every point, the rest is hashed; N > R: each
         * point covers a window of R shards at a hashed offset, so the balance depends on the
         * point hashes (which change with any default in the canonical text) much like plain
         * hashing: bounded loosely there, and never worse than hashing (below) */
        assert_true(st < (other[k] <= j->realizations ? 1.10 : 2.0));
        assert_true(st <= hs);
    }
    job_free(j);
    /* a single realization per point: only the offsets balance, like plain hashing */
    j = load("W: [8, 16]\nkappa: {logspace: [1e-4, 1e-1, 25]}\nrho_M: [0, 0.061]\n"
             "f0: {linspace: [0, 0.04, 5]}\nmotor_span: segment\nrealizations: 1\n");
    for (int N = 2; N <= 16; N *= 2) {
        double st = shard_costs(j, N, cost);
        double hs = hashed_imbalance(j, N);
        printf("  %d points x 1 realization, N = %2d: imbalance %.3f (per-realization hash %.3f)\n",
               j->n_points, N, st, hs);
        assert_true(st < (N <= 4 ? 1.25 : 1.8));
        /* with one realization per point both are a hash of the point: comparable, not
         * ordered (which one wins depends on the hashes) */
        assert_true(st <= 1.25 * hs);
    }
    job_free(j);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_cover_function),
        cmocka_unit_test(test_cover_store),
        cmocka_unit_test(test_claim_floor),
        cmocka_unit_test(test_stable),
        cmocka_unit_test(test_balance),
        cmocka_unit_test(test_cost_measured),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
