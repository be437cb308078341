/* store.c - the SQLite results store: checks before touching a file, forward migrations,
 * the runner lock, and the campaign transactions. The schema itself is in schema/NNN_*.sql files,
 * embedded byte for byte in store_schema.c. */
#define _GNU_SOURCE /* F_OFD_SETLK: a lock owned by the open file, not the process */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "clock.h"
#include "shard.h"
#include "store.h"

struct store {
    sqlite3 *db;
    char path[1024];
    int readonly, version, lock_fd;
    /* the run: job point ids sorted, with their job indices */
    int n_run;
    int64_t *run_ids;
    int *run_index;
    sqlite3_stmt *claim_pending, *claim_failed, *ins_result, *ins_curve, *set_done, *set_failed,
        *set_released;
    double last_sync; /* monotonic time of the last commit synced to disk */
    int claim_floor;  /* idx of the last pending claim: no pending row of the run lies below */
};

/* Results commit with synchronous = NORMAL (durable against any crash of the process, no
 * fsync); every SYNC_INTERVAL seconds one commit is made with FULL, which fsyncs the WAL and
 * so everything before it: a power cut loses at most that much work, which then reruns. */
#define SYNC_INTERVAL 5.0

#define NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

static int sql_fail(store *s, int rc, const char *what, char *err, size_t errlen)
{
    int full = rc == SQLITE_FULL || sqlite3_extended_errcode(s->db) == SQLITE_FULL;
    sqlite3_stmt *sts[] = {s->claim_pending, s->claim_failed, s->ins_result, s->ins_curve,
                           s->set_done,      s->set_failed,   s->set_released};
    for (size_t i = 0; i < sizeof sts / sizeof sts[0]; i++)
        if (sts[i])
            sqlite3_reset(sts[i]);
    if (full)
        snprintf(err, errlen, "%s: %s: the database or the disk is full (free space, then run the "
                 "same command again to resume)", s->path, what);
    else
        snprintf(err, errlen, "%s: %s: %s", s->path, what, sqlite3_errmsg(s->db));
    if (!sqlite3_get_autocommit(s->db))
        sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
    return full ? STORE_FULL : STORE_ERROR;
}

static int exec(store *s, const char *sql, const char *what, char *err, size_t errlen)
{
    int rc = sqlite3_exec(s->db, sql, NULL, NULL, NULL);
    return rc == SQLITE_OK ? 0 : sql_fail(s, rc, what, err, errlen);
}

static int pragma_int(sqlite3 *db, const char *sql, long long *out)
{
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db, sql, -1, &st, NULL);
    if (rc != SQLITE_OK)
        return rc;
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        *out = sqlite3_column_int64(st, 0);
        rc = SQLITE_OK;
    }
    sqlite3_finalize(st);
    return rc;
}

/* A file that exists must start with SQLite's magic before SQLite sees it. */
static int check_magic(const char *path, char *err, size_t errlen)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        if (errno == ENOENT)
            return 0; /* absent: created later */
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno)); /* e.g. a loop */
        return STORE_ERROR;
    }
    if (!S_ISREG(sb.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file", path);
        return STORE_REFUSED;
    }
    if (sb.st_size == 0)
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return STORE_ERROR;
    }
    char magic[16] = {0};
    size_t n = fread(magic, 1, sizeof magic, f);
    fclose(f);
    if (n != sizeof magic || memcmp(magic, "SQLite format 3", 16) != 0) {
        snprintf(err, errlen, "%s: not a SQLite database (refusing to touch it)", path);
        return STORE_REFUSED;
    }
    return 0;
}

/* The operating system's reason behind a failed open, as three strings to print after the
 * SQLite message: " (Read-only file system: DIR)", or empty. SQLite's own text ("unable to
 * open database file") does not say why. */
#define os_reason(db, path) os_reason_text(db, path, 0), os_reason_text(db, path, 1), \
                            os_reason_text(db, path, 2)
static const char *os_reason_text(sqlite3 *db, const char *path, int part)
{
    /* first the directory: where SQLite must create the file and its -wal and -shm files */
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash == dir ? (void)(slash[1] = 0) : (void)(*slash = 0);
    else
        snprintf(dir, sizeof dir, ".");
    int e = access(dir, W_OK) == 0 ? 0 : errno;
    if (!e && db)
        e = sqlite3_system_errno(db);
    if (!e)
        return "";
    return part == 0 ? " (" : part == 1 ? strerror(e) : ")";
}

static int migrate(store *s, char *err, size_t errlen)
{
    for (int v = s->version; v < store_n_migrations; v++) {
        if (exec(s, "BEGIN IMMEDIATE", "migrate", err, errlen))
            return STORE_ERROR;
        long long now = 0;
        /* another process may have migrated while we waited for the write lock */
        if (pragma_int(s->db, "PRAGMA user_version", &now) != SQLITE_OK)
            return sql_fail(s, SQLITE_ERROR, "migrate", err, errlen);
        if (now > v) {
            exec(s, "COMMIT", "migrate", err, errlen);
            v = (int)now - 1;
            continue;
        }
        char pragmas[128];
        snprintf(pragmas, sizeof pragmas, "PRAGMA application_id = %d; PRAGMA user_version = %d;",
                 STORE_APPLICATION_ID, v + 1);
        char what[160];
        snprintf(what, sizeof what, "applying %s", store_migrations[v].file);
        if (exec(s, store_migrations[v].sql, what, err, errlen) ||
            exec(s, pragmas, what, err, errlen) || exec(s, "COMMIT", what, err, errlen))
            return STORE_ERROR;
    }
    s->version = store_n_migrations;
    return 0;
}

int store_open(const char *path, int mode, store **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = check_magic(path, err, errlen);
    if (rc)
        return rc;
    store *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "%s: out of memory", path);
        return STORE_ERROR;
    }
    s->lock_fd = -1;
    s->readonly = mode == STORE_READONLY;
    snprintf(s->path, sizeof s->path, "%s", path);
    int flags = s->readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path, &s->db, flags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        snprintf(err, errlen, "%s: cannot open: %s%s%s%s", path,
                 s->db ? sqlite3_errmsg(s->db) : "out of memory", os_reason(s->db, path));
        store_close(s);
        return STORE_ERROR;
    }
    sqlite3_busy_timeout(s->db, 10000);
    /* read-only checks first: a refused file is never written to */
    long long app = 0, ver = 0, objects = 0;
    if (pragma_int(s->db, "PRAGMA application_id", &app) != SQLITE_OK ||
        pragma_int(s->db, "PRAGMA user_version", &ver) != SQLITE_OK ||
        pragma_int(s->db, "SELECT count(*) FROM sqlite_schema", &objects) != SQLITE_OK) {
        snprintf(err, errlen, "%s: cannot read: %s%s%s%s", path, sqlite3_errmsg(s->db),
                 os_reason(s->db, path));
        int notadb = sqlite3_errcode(s->db) == SQLITE_NOTADB; /* before s is freed */
        store_close(s);
        return notadb ? STORE_REFUSED : STORE_ERROR;
    }
    if (app != STORE_APPLICATION_ID && (app != 0 || objects > 0 || ver != 0)) {
        snprintf(err, errlen, "%s: a SQLite database of another application (application_id "
                 "0x%08llx, %lld schema objects), not a motornet store: refusing to touch it",
                 path, (unsigned long long)(app & 0xffffffffLL), objects);
        store_close(s);
        return STORE_REFUSED;
    }
    if (ver > store_n_migrations) {
        snprintf(err, errlen, "%s: schema version %lld is newer than this motornet's %d: use a "
                 "newer motornet", path, ver, store_n_migrations);
        store_close(s);
        return STORE_REFUSED;
    }
    s->version = (int)ver;
    if (s->readonly) {
        if (ver == 0) {
            snprintf(err, errlen, "%s: an empty database, not a motornet store", path);
            store_close(s);
            return STORE_REFUSED;
        }
        return *out = s, 0;
    }
    char mode_s[16] = "";
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(s->db, "PRAGMA journal_mode = WAL", -1, &st, NULL) == SQLITE_OK) {
        if (sqlite3_step(st) == SQLITE_ROW)
            snprintf(mode_s, sizeof mode_s, "%s", (const char *)sqlite3_column_text(st, 0));
        sqlite3_finalize(st);
    }
    if (strcmp(mode_s, "wal") != 0) {
        snprintf(err, errlen, "%s: cannot switch to WAL mode: %s", path, sqlite3_errmsg(s->db));
        store_close(s);
        return STORE_ERROR;
    }
    /* NORMAL is durable against a crash of the process in WAL mode; see SYNC_INTERVAL for
     * power cuts */
    if ((rc = exec(s, "PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;", "setup", err,
                   errlen)) ||
        (rc = migrate(s, err, errlen))) {
        store_close(s);
        return rc;
    }
    *out = s;
    return 0;
}

void store_close(store *s)
{
    if (!s)
        return;
    sqlite3_stmt *sts[] = {s->claim_pending, s->claim_failed, s->ins_result, s->ins_curve,
                           s->set_done,      s->set_failed,   s->set_released};
    for (size_t i = 0; i < sizeof sts / sizeof sts[0]; i++)
        sqlite3_finalize(sts[i]);
    if (s->db)
        sqlite3_close(s->db);
    if (s->lock_fd >= 0)
        close(s->lock_fd); /* drops the fcntl lock */
    free(s->run_ids);
    free(s->run_index);
    free(s);
}

sqlite3 *store_db(store *s) { return s->db; }
int store_version(store *s) { return s->version; }

/* ---------------------------------------------------------------- the runner lock */

static void lock_path(const char *path, char *out, size_t len) { snprintf(out, len, "%s.lock", path); }

/* Open-file-description locks where the kernel has them: unlike classic POSIX locks they are
 * not dropped when the process closes some other descriptor of the same file (as
 * store_runner_pid does). Both vanish when the holder dies. */
#ifdef F_OFD_SETLK
#define LOCK_SET F_OFD_SETLK
#define LOCK_GET F_OFD_GETLK
#else
#define LOCK_SET F_SETLK
#define LOCK_GET F_GETLK
#endif

/* The pid written into the lock file by its holder (0 if unreadable). */
static long lock_file_pid(int fd)
{
    char buf[32] = {0};
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    return n > 0 ? strtol(buf, NULL, 10) : 0;
}

int store_lock(store *s, char *err, size_t errlen)
{
    char lp[1100];
    lock_path(s->path, lp, sizeof lp);
    int fd = open(lp, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open the runner lock: %s", lp, strerror(errno));
        return STORE_ERROR;
    }
    struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    if (fcntl(fd, LOCK_SET, &fl) != 0) {
        int e = errno;
        long pid = lock_file_pid(fd);
        close(fd);
        if (e == EACCES || e == EAGAIN) {
            snprintf(err, errlen, "%s: another motornet run (pid %ld) is writing this database: "
                     "wait for it to finish or stop it", s->path, pid);
            return STORE_LOCKED;
        }
        snprintf(err, errlen, "%s: cannot lock: %s", lp, strerror(e));
        return STORE_ERROR;
    }
    /* the holder's pid, for people; the lock itself is the kernel's */
    char buf[32];
    int n = snprintf(buf, sizeof buf, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, buf, (size_t)n, 0) != n) {
        snprintf(err, errlen, "%s: cannot write the runner lock: %s", lp, strerror(errno));
        close(fd);
        return STORE_ERROR;
    }
    s->lock_fd = fd;
    return 0;
}

long store_runner_pid(const char *path)
{
    char lp[1100];
    lock_path(path, lp, sizeof lp);
    int fd = open(lp, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    struct flock q = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    long pid = 0;
    if (fcntl(fd, LOCK_GET, &q) == 0 && q.l_type != F_UNLCK)
        pid = q.l_pid > 0 ? (long)q.l_pid : lock_file_pid(fd);
    close(fd);
    return pid;
}

int store_reclaim(store *s, char *err, size_t errlen)
{
    if (s->lock_fd < 0) {
        snprintf(err, errlen, "%s: reclaiming needs the runner lock", s->path);
        return STORE_ERROR;
    }
    int rc = exec(s, "UPDATE realizations SET status = 'pending', runner = NULL, started = NULL "
                     "WHERE status = 'running'", "reclaim", err, errlen);
    return rc ? rc : sqlite3_changes(s->db);
}

/* ---------------------------------------------------------------- submitting a campaign */

static int prep(store *s, sqlite3_stmt **st, const char *sql, char *err, size_t errlen)
{
    if (*st) {
        sqlite3_reset(*st);
        sqlite3_clear_bindings(*st);
        return 0;
    }
    if (sqlite3_prepare_v3(s->db, sql, -1, SQLITE_PREPARE_PERSISTENT, st, NULL) != SQLITE_OK)
        return sql_fail(s, SQLITE_ERROR, "prepare", err, errlen);
    return 0;
}

static void bind_text(sqlite3_stmt *st, int i, const char *t) { sqlite3_bind_text(st, i, t, -1, SQLITE_TRANSIENT); }

int store_add_campaign(store *s, const job *j, const char *code_version, store_added *a,
                       int64_t *point_ids, char *err, size_t errlen)
{
    sqlite3_stmt *st = NULL, *ins_p = NULL, *sel_p = NULL, *ins_r = NULL;
    int rc;
    memset(a, 0, sizeof *a);
    if ((rc = exec(s, "BEGIN IMMEDIATE", "submit", err, errlen)))
        return rc;
#define PREP(stp, sql)                                                                        \
    if (sqlite3_prepare_v2(s->db, (sql), -1, (stp), NULL) != SQLITE_OK)                      \
        goto fail;
#define STEP_DONE(stp)                                                                        \
    if ((rc = sqlite3_step(stp)) != SQLITE_DONE)                                              \
        goto fail;

    PREP(&st, "SELECT id, seed, yaml_hash FROM campaigns WHERE name = ?1");
    bind_text(st, 1, j->name);
    rc = sqlite3_step(st);
    char old_hash[17] = "";
    if (rc == SQLITE_ROW) {
        a->campaign_id = sqlite3_column_int64(st, 0);
        uint64_t seed = (uint64_t)sqlite3_column_int64(st, 1);
        snprintf(old_hash, sizeof old_hash, "%s", (const char *)sqlite3_column_text(st, 2));
        if (seed != j->seed) {
            sqlite3_finalize(st);
            sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
            snprintf(err, errlen, "%s:%d:%d: seed %llu differs from the seed %llu of the campaign "
                     "'%s' already in %s: give this job another name", j->file,
                     j->seed_line ? j->seed_line : 1, j->seed_col ? j->seed_col : 1,
                     (unsigned long long)j->seed, (unsigned long long)seed, j->name, s->path);
            return STORE_CONFLICT;
        }
    } else if (rc != SQLITE_DONE)
        goto fail;
    sqlite3_finalize(st);
    st = NULL;
    if (!a->campaign_id) {
        PREP(&st, "INSERT INTO campaigns (name, yaml, yaml_hash, seed, code_version, created) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, " NOW ")");
        bind_text(st, 1, j->name);
        sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
        bind_text(st, 3, j->yaml_hash);
        sqlite3_bind_int64(st, 4, (sqlite3_int64)j->seed);
        bind_text(st, 5, code_version);
        STEP_DONE(st);
        a->campaign_id = sqlite3_last_insert_rowid(s->db);
        a->created = 1;
        sqlite3_finalize(st);
        st = NULL;
    }

    PREP(&ins_p, "INSERT INTO points (campaign_id, hash, W, Q, kappa, rho_m, f0, sigma_m, motor, "
                 "n_sub, settings, canonical) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                 "?11, ?12) ON CONFLICT (campaign_id, hash) DO NOTHING");
    PREP(&sel_p, "SELECT id FROM points WHERE campaign_id = ?1 AND hash = ?2");
    PREP(&ins_r, "INSERT INTO realizations (point_id, idx, seed) VALUES (?1, ?2, ?3) "
                 "ON CONFLICT (point_id, idx) DO NOTHING");
    for (int i = 0; i < j->n_points; i++) {
        const job_point *pt = &j->points[i];
        const net_params *np = &pt->p.net;
        sqlite3_reset(ins_p);
        sqlite3_bind_int64(ins_p, 1, a->campaign_id);
        bind_text(ins_p, 2, pt->hash);
        sqlite3_bind_int(ins_p, 3, np->W);
        sqlite3_bind_double(ins_p, 4, np->Q);
        sqlite3_bind_double(ins_p, 5, np->kappa);
        sqlite3_bind_double(ins_p, 6, np->rho_m);
        sqlite3_bind_double(ins_p, 7, np->f0);
        sqlite3_bind_double(ins_p, 8, np->rho_m * np->f0);
        bind_text(ins_p, 9, job_motor_name(np->motor));
        sqlite3_bind_int(ins_p, 10, np->n_sub);
        bind_text(ins_p, 11, pt->settings);
        bind_text(ins_p, 12, pt->canon);
        STEP_DONE(ins_p);
        int64_t pid;
        if (sqlite3_changes(s->db) == 1) {
            pid = sqlite3_last_insert_rowid(s->db);
            a->new_points++;
        } else {
            sqlite3_reset(sel_p);
            sqlite3_bind_int64(sel_p, 1, a->campaign_id);
            bind_text(sel_p, 2, pt->hash);
            if ((rc = sqlite3_step(sel_p)) != SQLITE_ROW)
                goto fail;
            pid = sqlite3_column_int64(sel_p, 0);
        }
        if (point_ids)
            point_ids[i] = pid;
        for (int k = 0; k < j->realizations; k++) {
            sqlite3_reset(ins_r);
            sqlite3_bind_int64(ins_r, 1, pid);
            sqlite3_bind_int(ins_r, 2, k);
            sqlite3_bind_int64(ins_r, 3, (sqlite3_int64)job_seed(j->seed, np->W, np->Q, k));
            STEP_DONE(ins_r);
            a->new_realizations += sqlite3_changes(s->db);
        }
    }
    if (strcmp(old_hash, j->yaml_hash) != 0) {
        /* another job file for this campaign: keep it, and make it the current one */
        PREP(&st, "INSERT INTO submissions (campaign_id, yaml, yaml_hash, code_version, "
                  "submitted, new_points, new_realizations) VALUES (?1, ?2, ?3, ?4, " NOW
                  ", ?5, ?6) ON CONFLICT (campaign_id, yaml_hash) DO NOTHING");
        sqlite3_bind_int64(st, 1, a->campaign_id);
        sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
        bind_text(st, 3, j->yaml_hash);
        bind_text(st, 4, code_version);
        sqlite3_bind_int(st, 5, a->new_points);
        sqlite3_bind_int(st, 6, a->new_realizations);
        STEP_DONE(st);
        sqlite3_finalize(st);
        st = NULL;
        PREP(&st, "UPDATE campaigns SET yaml = ?2, yaml_hash = ?3 WHERE id = ?1");
        sqlite3_bind_int64(st, 1, a->campaign_id);
        sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
        bind_text(st, 3, j->yaml_hash);
        STEP_DONE(st);
    }
    sqlite3_finalize(st);
    sqlite3_finalize(ins_p);
    sqlite3_finalize(sel_p);
    sqlite3_finalize(ins_r);
    return exec(s, "COMMIT", "submit", err, errlen);
fail:
    rc = sql_fail(s, rc, "submit", err, errlen);
    sqlite3_finalize(st);
    sqlite3_finalize(ins_p);
    sqlite3_finalize(sel_p);
    sqlite3_finalize(ins_r);
    return rc == STORE_OK ? STORE_ERROR : rc;
#undef PREP
#undef STEP_DONE
}

/* ---------------------------------------------------------------- running */

static int cmp_pair(const void *a, const void *b)
{
    const int64_t *x = a, *y = b;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

int store_run_begin(store *s, const job *j, const int64_t *point_ids, char *err, size_t errlen)
{
    int rc;
    int64_t *pairs = malloc((size_t)j->n_points * 2 * sizeof *pairs);
    free(s->run_ids);
    free(s->run_index);
    s->run_ids = malloc((size_t)j->n_points * sizeof *s->run_ids);
    s->run_index = malloc((size_t)j->n_points * sizeof *s->run_index);
    if (!pairs || !s->run_ids || !s->run_index) {
        free(pairs);
        snprintf(err, errlen, "%s: out of memory", s->path);
        return STORE_ERROR;
    }
    for (int i = 0; i < j->n_points; i++)
        pairs[2 * i] = point_ids[i], pairs[2 * i + 1] = i;
    qsort(pairs, (size_t)j->n_points, 2 * sizeof *pairs, cmp_pair);
    for (int i = 0; i < j->n_points; i++)
        s->run_ids[i] = pairs[2 * i], s->run_index[i] = (int)pairs[2 * i + 1];
    s->n_run = j->n_points;
    s->claim_floor = 0;
    free(pairs);

    /* smod, srem: the run's realizations of a point are those with idx % smod = srem (one
     * shard of a partitioned campaign; 1, 0 for all of them) */
    if ((rc = exec(s, "CREATE TEMP TABLE IF NOT EXISTS run_points (point_id INTEGER PRIMARY "
                      "KEY, nreal INTEGER NOT NULL, smod INTEGER NOT NULL DEFAULT 1, srem "
                      "INTEGER NOT NULL DEFAULT 0); DELETE FROM temp.run_points;",
                   "run", err, errlen)))
        return rc;
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(s->db, "INSERT INTO temp.run_points (point_id, nreal) VALUES (?1, ?2)", -1, &st,
                           NULL) != SQLITE_OK)
        return sql_fail(s, SQLITE_ERROR, "run", err, errlen);
    exec(s, "BEGIN", "run", err, errlen);
    for (int i = 0; i < s->n_run; i++) {
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, s->run_ids[i]);
        sqlite3_bind_int(st, 2, j->realizations);
        if ((rc = sqlite3_step(st)) != SQLITE_DONE) {
            sqlite3_finalize(st);
            return sql_fail(s, rc, "run", err, errlen);
        }
    }
    sqlite3_finalize(st);
    return exec(s, "COMMIT", "run", err, errlen);
}

int store_run_shard(store *s, const job *j, int shard, int nshards, char *err, size_t errlen)
{
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(s->db, "UPDATE temp.run_points SET smod = ?2, srem = ?3 WHERE "
                           "point_id = ?1", -1, &st, NULL) != SQLITE_OK)
        return sql_fail(s, SQLITE_ERROR, "shard", err, errlen);
    int rc = exec(s, "BEGIN", "shard", err, errlen);
    for (int i = 0; !rc && i < s->n_run; i++) {
        /* shard_of(hash, idx, N) == shard  <=>  idx % N == (shard - offset) mod N */
        int off = shard_offset(j->points[s->run_index[i]].hash, nshards);
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, s->run_ids[i]);
        sqlite3_bind_int(st, 2, nshards);
        sqlite3_bind_int(st, 3, ((shard - off) % nshards + nshards) % nshards);
        if ((rc = sqlite3_step(st)) != SQLITE_DONE) {
            sqlite3_finalize(st);
            return sql_fail(s, rc, "shard", err, errlen);
        }
        rc = 0;
    }
    sqlite3_finalize(st);
    return rc ? rc : exec(s, "COMMIT", "shard", err, errlen);
}

static int run_index_of(const store *s, int64_t point_id)
{
    int lo = 0, hi = s->n_run - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (s->run_ids[mid] == point_id)
            return s->run_index[mid];
        if (s->run_ids[mid] < point_id)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* Both claims walk the status index in (idx, point) order and stop at the first row of the
 * run, so a claim costs the same at 100 or 100,000 rows. The pending claim starts at the idx
 * of the previous one (claims go in that order, so none of the run's pending rows lies below
 * it): without that floor a shard's claims would walk past every pending row of the other
 * shards (54 ms per claim late in a 25,000-realization shard of 100,000). */
#define CLAIM_SQL(cond)                                                                       \
    "UPDATE realizations SET status = 'running', attempts = attempts + 1, runner = ?1, "     \
    "started = " NOW " WHERE id = (SELECT r.id FROM realizations r JOIN temp.run_points t "  \
    "ON t.point_id = r.point_id WHERE " cond " AND r.idx < t.nreal AND r.idx % t.smod = "  \
    "t.srem ORDER BY r.idx, "                                                               \
    "r.point_id LIMIT 1) RETURNING id, point_id, idx, seed, attempts"

int store_claim(store *s, int max_attempts, const char *runner, store_task *t, char *err,
                size_t errlen)
{
    for (int pass = 0; pass < 2; pass++) {
        sqlite3_stmt **st = pass ? &s->claim_failed : &s->claim_pending;
        int rc = prep(s, st,
                      pass ? CLAIM_SQL("r.status = 'failed' AND r.attempts < ?2")
                           : CLAIM_SQL("r.status = 'pending' AND r.idx >= ?3"),
                      err, errlen);
        if (rc)
            return rc;
        bind_text(*st, 1, runner);
        if (pass)
            sqlite3_bind_int(*st, 2, max_attempts);
        else
            sqlite3_bind_int(*st, 3, s->claim_floor);
        rc = sqlite3_step(*st);
        if (rc == SQLITE_ROW) {
            t->realization_id = sqlite3_column_int64(*st, 0);
            t->point_id = sqlite3_column_int64(*st, 1);
            t->idx = sqlite3_column_int(*st, 2);
            t->seed = (uint64_t)sqlite3_column_int64(*st, 3);
            t->attempts = sqlite3_column_int(*st, 4);
            t->point_index = run_index_of(s, t->point_id);
            if (!pass)
                s->claim_floor = t->idx;
            rc = sqlite3_step(*st);
            sqlite3_reset(*st);
            if (rc != SQLITE_DONE)
                return sql_fail(s, rc, "claim", err, errlen);
            if (t->point_index < 0) {
                snprintf(err, errlen, "%s: claimed point %lld is not in the run", s->path,
                         (long long)t->point_id);
                return STORE_ERROR;
            }
            return 1;
        }
        sqlite3_reset(*st);
        if (rc != SQLITE_DONE)
            return sql_fail(s, rc, "claim", err, errlen);
        if (!pass && s->claim_floor > 0) { /* a row given back below the floor: look again */
            s->claim_floor = 0;
            pass--;
        }
    }
    return 0;
}

static void bind_real(sqlite3_stmt *st, int i, double x)
{
    if (isfinite(x))
        sqlite3_bind_double(st, i, x);
    else
        sqlite3_bind_null(st, i);
}

int store_write_result(store *s, const store_task *t, const realize_result *r, char *err,
                       size_t errlen)
{
    int rc;
    if ((rc = prep(s, &s->ins_result,
                   "INSERT INTO results (realization_id, G, G_fd, G0, G_aff, Gamma, sigma_c, "
                   "energy, e_stretch, e_bend, e_motor, bend_fraction, sigma0, max_force, "
                   "converged, folded_fraction, n_crosslinks, n_motors, n_filaments, maxwell, "
                   "evaluations) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
                   "?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21)",
                   err, errlen)) ||
        (rc = prep(s, &s->ins_curve,
                   "INSERT INTO curves (realization_id, step, gamma, sigma, K, energy, "
                   "bend_fraction) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                   err, errlen)) ||
        (rc = prep(s, &s->set_done,
                   "UPDATE realizations SET status = 'done', error = NULL, finished = " NOW
                   ", wall_s = ?2, iterations = ?3, n_nodes = ?4, n_bonds = ?5, stop_reason = ?6 "
                   "WHERE id = ?1 AND status = 'running'",
                   err, errlen)))
        return rc;
    int sync = clock_now_s() - s->last_sync > SYNC_INTERVAL;
    if (sync && (rc = exec(s, "PRAGMA synchronous = FULL", "write result", err, errlen)))
        return rc;
    if ((rc = exec(s, "BEGIN IMMEDIATE", "write result", err, errlen)))
        return rc;
    sqlite3_stmt *st = s->ins_result;
    double elastic = r->e.stretch + r->e.bend;
    sqlite3_bind_int64(st, 1, t->realization_id);
    bind_real(st, 2, r->G);
    bind_real(st, 3, r->G_fd);
    bind_real(st, 4, r->G0);
    bind_real(st, 5, r->G_aff);
    bind_real(st, 6, r->Gamma);
    bind_real(st, 7, r->sigma_c);
    bind_real(st, 8, r->e.total);
    bind_real(st, 9, r->e.stretch);
    bind_real(st, 10, r->e.bend);
    bind_real(st, 11, r->e.motor);
    bind_real(st, 12, elastic > 0 ? r->e.bend / elastic : NAN);
    bind_real(st, 13, r->e.sigma);
    bind_real(st, 14, r->max_force);
    sqlite3_bind_int(st, 15, r->converged != 0);
    bind_real(st, 16, r->folded_fraction);
    sqlite3_bind_int(st, 17, r->n_crosslinks);
    sqlite3_bind_int(st, 18, r->n_motors);
    sqlite3_bind_int(st, 19, r->n_filaments);
    sqlite3_bind_int(st, 20, r->maxwell);
    sqlite3_bind_int(st, 21, r->evaluations);
    if ((rc = sqlite3_step(st)) != SQLITE_DONE)
        return sql_fail(s, rc, "write result", err, errlen);
    for (int i = 0; i < r->n_curve; i++) {
        const curve_point *c = &r->curve[i];
        st = s->ins_curve;
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, t->realization_id);
        sqlite3_bind_int(st, 2, i);
        sqlite3_bind_double(st, 3, isfinite(c->gamma) ? c->gamma : 0);
        bind_real(st, 4, c->sigma);
        bind_real(st, 5, c->K);
        bind_real(st, 6, c->energy);
        bind_real(st, 7, c->bend_fraction);
        if ((rc = sqlite3_step(st)) != SQLITE_DONE)
            return sql_fail(s, rc, "write curve", err, errlen);
    }
    st = s->set_done;
    sqlite3_bind_int64(st, 1, t->realization_id);
    bind_real(st, 2, r->wall_s);
    sqlite3_bind_int(st, 3, r->iterations);
    sqlite3_bind_int(st, 4, r->n_nodes);
    sqlite3_bind_int(st, 5, r->n_bonds);
    bind_text(st, 6, r->stop_reason);
    if ((rc = sqlite3_step(st)) != SQLITE_DONE)
        return sql_fail(s, rc, "write result", err, errlen);
    if (sqlite3_changes(s->db) != 1) {
        sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
        snprintf(err, errlen, "%s: realization %lld is no longer running", s->path,
                 (long long)t->realization_id);
        return STORE_ERROR;
    }
    if ((rc = exec(s, "COMMIT", "write result", err, errlen)))
        return rc;
    if (sync) {
        s->last_sync = clock_now_s();
        return exec(s, "PRAGMA synchronous = NORMAL", "write result", err, errlen);
    }
    return 0;
}

int store_fail(store *s, const store_task *t, const char *message, double wall_s, char *err,
               size_t errlen)
{
    int rc = prep(s, &s->set_failed,
                  "UPDATE realizations SET status = 'failed', error = ?2, finished = " NOW
                  ", wall_s = ?3 WHERE id = ?1 AND status = 'running'",
                  err, errlen);
    if (rc)
        return rc;
    sqlite3_bind_int64(s->set_failed, 1, t->realization_id);
    bind_text(s->set_failed, 2, message);
    bind_real(s->set_failed, 3, wall_s);
    rc = sqlite3_step(s->set_failed);
    sqlite3_reset(s->set_failed);
    return rc == SQLITE_DONE ? 0 : sql_fail(s, rc, "record failure", err, errlen);
}

int store_release(store *s, const store_task *t, char *err, size_t errlen)
{
    int rc = prep(s, &s->set_released,
                  "UPDATE realizations SET status = 'pending', attempts = max(attempts - 1, 0), "
                  "runner = NULL, started = NULL WHERE id = ?1 AND status = 'running'",
                  err, errlen);
    if (rc)
        return rc;
    sqlite3_bind_int64(s->set_released, 1, t->realization_id);
    rc = sqlite3_step(s->set_released);
    sqlite3_reset(s->set_released);
    return rc == SQLITE_DONE ? 0 : sql_fail(s, rc, "release", err, errlen);
}

int store_run_counts(store *s, int max_attempts, store_counts *c, char *err, size_t errlen)
{
    sqlite3_stmt *st;
    memset(c, 0, sizeof *c);
    if (sqlite3_prepare_v2(s->db,
                           "SELECT count(*), total(r.status = 'done'), total(r.status = 'failed'), "
                           "total(r.status = 'pending'), total(r.status = 'running'), "
                           "total(r.status = 'failed' AND r.attempts >= ?1) FROM temp.run_points "
                           "t JOIN realizations r ON r.point_id = t.point_id AND r.idx < t.nreal "
                           "AND r.idx % t.smod = t.srem",
                           -1, &st, NULL) != SQLITE_OK)
        return sql_fail(s, SQLITE_ERROR, "count", err, errlen);
    sqlite3_bind_int(st, 1, max_attempts);
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        c->total = sqlite3_column_int64(st, 0);
        c->done = sqlite3_column_int64(st, 1);
        c->failed = sqlite3_column_int64(st, 2);
        c->pending = sqlite3_column_int64(st, 3);
        c->running = sqlite3_column_int64(st, 4);
        c->exhausted = sqlite3_column_int64(st, 5);
    }
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 0 : sql_fail(s, rc, "count", err, errlen);
}
