/* cli_merge.c - `motornet merge TARGET.db SHARD.db ...`: puts the shard databases of a campaign
 * (written by `motornet run --shard I/N`, docs/CLUSTER.md) together into one store. Every shard
 * holds the campaign's whole grid (its own realizations run, the others pending), so the
 * merged store knows the grid even when shards are missing, and `status` shows what is left.
 *
 * All shards are checked before anything is written: each must be a motornet store of this
 * schema version whose campaigns agree with those of the target and of the shards before it
 * (same seed and job hash for the same name); a campaign of another name comes in beside
 * the target's own. Then one shard at a time, one transaction
 * each (store_merge_shard, store_merge.c): a done realization of the shard replaces a pending
 * or failed one of the target, and a done one of the target is never touched. Merging twice,
 * or overlapping shards, adds nothing. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "clock.h"
#include "err.h"
#include "store.h"

/* The points of the store whose adaptive rule calls for another batch (status's 'batch due'),
 * 0 if it cannot tell. */
static long long batches_due(store *s)
{
    store_rows *q;
    store_status_row r;
    char err[256];
    long long due = 0;
    if (store_status(s, NULL, &q, err, sizeof err))
        return 0;
    while (store_status_next(q, &r, err, sizeof err) == 1)
        due += r.ad.state == STORE_BATCH_DUE;
    store_rows_close(q);
    return due;
}

static const char MERGE_USAGE[] = "motornet merge TARGET.db SHARD.db [SHARD.db ...] [--extend] "
                                  "[--rollback-journal] [--quiet]";

static const store_campaign_id *set_find(const store_campaigns *cs, const char *name)
{
    for (int i = 0; i < cs->n; i++)
        if (!strcmp(cs->c[i].name, name))
            return &cs->c[i];
    return NULL;
}

/* Checks one shard without writing to it: a motornet store of this schema version whose
 * campaigns agree with those of the same name in ref (its others are added to ref). 0, or STORE_REFUSED or
 * STORE_ERROR with a message. */
static int check_shard(const char *path, const char *target, store_campaigns *ref, int extend,
                       char *err, size_t errlen)
{
    struct stat a, b;
    if (stat(path, &a) != 0) {
        err_set(err, errlen, "%s: %s", path, strerror(errno));
        return STORE_REFUSED;
    }
    if (stat(target, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
        err_set(err, errlen, "%s: is the target itself", path);
        return STORE_REFUSED;
    }
    store *s = NULL;
    int rc = store_open(path, STORE_READONLY, &s, err, errlen);
    if (rc)
        return rc;
    if (store_version(s) != store_n_migrations) {
        err_set(err, errlen,
                "%s: schema version %d, but this motornet writes version %d: merge "
                "shards written by the same motornet (refusing)",
                path, store_version(s), store_n_migrations);
        store_close(s);
        return STORE_REFUSED;
    }
    store_campaigns cs = {0};
    rc = store_read_campaigns(s, path, &cs, err, errlen);
    store_close(s);
    if (rc) {
        free(cs.c);
        return STORE_ERROR;
    }
    for (int i = 0; i < cs.n && !rc; i++) {
        const store_campaign_id *c = &cs.c[i], *r = set_find(ref, c->name);
        /* a campaign the target does not hold comes in whole, beside the others: every row
         * of the merge is keyed by the campaign's name, so it touches no other campaign */
        if (!r) {
            if (store_campaigns_add(ref, c))
                rc = STORE_ERROR;
        } else if (r->seed != c->seed) {
            err_set(err, errlen,
                    "%s: a shard of another campaign: campaign '%s' has seed %lld "
                    "there but %lld in %s (refusing)",
                    path, c->name, c->seed, r->seed, target);
            rc = STORE_REFUSED;
        } else if (!extend && strcmp(r->yaml_hash, c->yaml_hash) != 0) {
            err_set(err, errlen,
                    "%s: a shard of another campaign: campaign '%s' has job hash %s "
                    "there but %s in %s (refusing; --extend merges a grown grid of the same "
                    "campaign)",
                    path, c->name, c->yaml_hash, r->yaml_hash, target);
            rc = STORE_REFUSED;
        }
    }
    free(cs.c);
    return rc;
}

/* The closing line of a merge: how many shards, and what is left to run in the target. */
static void print_merged(store *s, int n_shards, const char *target, long long missing,
                         double seconds)
{
    fprintf(stderr, "merged %d shards into %s in %.3f s; ", n_shards, target, seconds);
    long long due = batches_due(s);
    if (missing)
        fprintf(stderr, "%lld realizations are not done (motornet status --db %s)\n", missing,
                target);
    else if (due)
        fprintf(stderr,
                "every realization so far is done, but %lld points of an adaptive rule are "
                "due another batch: the next run of each shard adds it (docs/CLUSTER.md)\n",
                due);
    else
        fprintf(stderr, "every realization is done\n");
}

int cmd_merge(int argc, char **argv)
{
    int quiet = 0, extend = 0, rollback = 0, n_pos = 0;
    const char **pos = calloc((size_t)argc, sizeof *pos);
    if (!pos)
        return 1;
    int status = 2;
    const opt o[] = {
        {"--extend", OPT_FLAG, &extend,
         "accept shards of a grown job of the same campaign (same name and seed)", NULL, NULL},
        {"--rollback-journal", OPT_FLAG, &rollback,
         "write TARGET with a rollback journal, not WAL: no -wal and -shm files beside it, even "
         "when it is read (a file on a shared file system: docs/CLUSTER.md)",
         NULL, NULL},
        {"--quiet", OPT_FLAG, &quiet, "no report per shard", NULL, NULL},
    };
    const int n_o = (int)(sizeof o / sizeof o[0]);
    int rc = opts_parse_args("merge", o, n_o, argc, argv, pos, argc, &n_pos);
    if (rc == 1) {
        opts_print_help(stdout, MERGE_USAGE,
                        "Merges shard databases (motornet run --shard I/N) into TARGET "
                        "(created if absent),\none shard at a time, one transaction each. "
                        "Idempotent: merging again or\noverlapping shards adds nothing; a done "
                        "result is never replaced. Every shard is\nchecked first (a motornet "
                        "store of this schema version, of the target's\ncampaign: same name, "
                        "seed and job hash) and nothing is written if one is refused.",
                        o, n_o);
        free(pos);
        return 0;
    }
    if (rc)
        goto out;
    if (n_pos < 2) {
        fprintf(stderr, "usage: %s\n", MERGE_USAGE);
        goto out;
    }
    store_merge_begin();
    const char *target = pos[0];
    char err[1024];
    store_campaigns ref = {0};
    store *s = NULL;
    /* 1. checks, writing nothing anywhere */
    if (access(target, F_OK) == 0) {
        if ((rc = store_open(target, STORE_READONLY, &s, err, sizeof err)) ||
            (rc = store_read_campaigns(s, target, &ref, err, sizeof err))) {
            cli_error("merge", "%s", err);
            status = cli_store_status(rc);
            store_close(s);
            goto out_ref;
        }
        store_close(s);
        s = NULL;
    }
    for (int i = 1; i < n_pos; i++)
        if ((rc = check_shard(pos[i], target, &ref, extend, err, sizeof err))) {
            cli_error("merge", "%s\nnothing merged", err);
            status = cli_store_status(rc);
            goto out_ref;
        }
    /* 2. the merge, one shard at a time */
    status = 1;
    if ((rc = store_open(target, rollback ? STORE_READWRITE_ROLLBACK : STORE_READWRITE, &s, err,
                         sizeof err)) ||
        (rc = store_lock(s, err, sizeof err))) {
        cli_error("merge", "%s", err);
        status = cli_store_status(rc);
        goto out_store;
    }
    double t_all = clock_now_s();
    long long missing = 0;
    for (int i = 1; i < n_pos; i++) {
        store_merge_counts mc;
        double t0 = clock_now_s();
        if ((rc = store_merge_shard(s, pos[i], &mc, err, sizeof err))) {
            cli_error("merge", "%s\n%s%s is as it was before this shard", err,
                      i > 1 ? "the shards before it are merged; " : "", target);
            status = cli_store_status(rc);
            goto out_store;
        }
        missing = mc.missing;
        if (!quiet)
            fprintf(stderr,
                    "%s: %lld results merged (%lld new realizations, %lld updated, %lld "
                    "curve rows) in %.3f s\n",
                    pos[i], mc.results, mc.new_real, mc.updated, mc.curves, clock_now_s() - t0);
    }
    if (!quiet)
        print_merged(s, n_pos - 1, target, missing, clock_now_s() - t_all);
    status = 0;
out_store:
    store_close(s);
out_ref:
    free(ref.c);
out:
    free(pos);
    return status;
}
