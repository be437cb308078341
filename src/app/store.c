/* store.c - the SQLite results store: checks before touching a file, forward migrations, the
 * runner lock, and the helpers of the other store*.c files. The schema itself is in the
 * schema/NNN_name.sql files, compiled in byte for byte (tools/schema_c.sh writes
 * build/gen/store_schema.c from them). */
#define _GNU_SOURCE /* F_OFD_SETLK: a lock owned by the open file, not the process */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "clock.h"
#include "err.h"
#include "store_impl.h"

int store_sql_fail(store *s, int rc, const char *what, char *err, size_t errlen)
{
    int full = rc == SQLITE_FULL || sqlite3_extended_errcode(s->db) == SQLITE_FULL;
    sqlite3_stmt *sts[] = {s->claim_pending, s->claim_failed, s->ins_result,   s->ins_curve,
                           s->set_done,      s->set_failed,   s->set_released, s->ins_attempt};
    for (size_t i = 0; i < sizeof sts / sizeof sts[0]; i++)
        if (sts[i])
            sqlite3_reset(sts[i]);
    if (full)
        err_set(err, errlen,
                "%s: %s: the database or the disk is full (free space, then run the "
                "same command again to resume)",
                s->path, what);
    else
        err_set(err, errlen, "%s: %s: %s", s->path, what, sqlite3_errmsg(s->db));
    if (!sqlite3_get_autocommit(s->db))
        sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
    return full ? STORE_FULL : STORE_ERROR;
}

int store_exec(store *s, const char *sql, const char *what, char *err, size_t errlen)
{
    int rc = sqlite3_exec(s->db, sql, NULL, NULL, NULL);
    return rc == SQLITE_OK ? 0 : store_sql_fail(s, rc, what, err, errlen);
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
        err_set(err, errlen, "%s: cannot open: %s", path, strerror(errno)); /* e.g. a loop */
        return STORE_ERROR;
    }
    if (!S_ISREG(sb.st_mode)) {
        err_set(err, errlen, "%s: not a regular file", path);
        return STORE_REFUSED;
    }
    if (sb.st_size == 0)
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        err_set(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return STORE_ERROR;
    }
    char magic[16] = {0};
    size_t n = fread(magic, 1, sizeof magic, f);
    fclose(f);
    if (n != sizeof magic || memcmp(magic, "SQLite format 3", 16) != 0) {
        err_set(err, errlen, "%s: not a SQLite database (refusing to touch it)", path);
        return STORE_REFUSED;
    }
    return 0;
}

/* The operating system's reason behind a failed open, as three strings to print after the
 * SQLite message: " (Read-only file system: DIR)", or empty. SQLite's own text ("unable to
 * open database file") does not say why. */
#define os_reason(db, path)                                                                        \
    os_reason_text(db, path, 0), os_reason_text(db, path, 1), os_reason_text(db, path, 2)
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

/* motornet_point_identity(canonical) and motornet_hash(text) for the migrations (schema/
 * 007_attempts.sql rehashes the points of older stores with canon.h's functions). */
static void sql_point_identity(sqlite3_context *cx, int argc, sqlite3_value **argv)
{
    (void)argc;
    const char *c = (const char *)sqlite3_value_text(argv[0]);
    char buf[1024];
    canon_identity_text(c ? c : "", buf, sizeof buf);
    sqlite3_result_text(cx, buf, -1, SQLITE_TRANSIENT);
}

static void sql_hash(sqlite3_context *cx, int argc, sqlite3_value **argv)
{
    (void)argc;
    const char *c = (const char *)sqlite3_value_text(argv[0]);
    char h[17];
    canon_hex64(canon_fnv1a64(c ? c : "", c ? strlen(c) : 0), h);
    sqlite3_result_text(cx, h, -1, SQLITE_TRANSIENT);
}

static int register_functions(sqlite3 *db)
{
    int flags = SQLITE_UTF8 | SQLITE_DETERMINISTIC;
    int rc = sqlite3_create_function(db, "motornet_point_identity", 1, flags, NULL,
                                     sql_point_identity, NULL, NULL);
    return rc == SQLITE_OK
               ? sqlite3_create_function(db, "motornet_hash", 1, flags, NULL, sql_hash, NULL, NULL)
               : rc;
}

static int migrate(store *s, char *err, size_t errlen)
{
    if (s->version < store_n_migrations && register_functions(s->db) != SQLITE_OK)
        return store_sql_fail(s, SQLITE_ERROR, "migrate", err, errlen);
    for (int v = s->version; v < store_n_migrations; v++) {
        if (store_exec(s, "BEGIN IMMEDIATE", "migrate", err, errlen))
            return STORE_ERROR;
        long long now = 0;
        /* another process may have migrated while we waited for the write lock */
        if (pragma_int(s->db, "PRAGMA user_version", &now) != SQLITE_OK)
            return store_sql_fail(s, SQLITE_ERROR, "migrate", err, errlen);
        if (now > v) {
            if (store_exec(s, "COMMIT", "migrate", err, errlen))
                return STORE_ERROR;
            v = (int)now - 1;
            continue;
        }
        char pragmas[128];
        snprintf(pragmas, sizeof pragmas, "PRAGMA application_id = %d; PRAGMA user_version = %d;",
                 STORE_APPLICATION_ID, v + 1);
        char what[160];
        snprintf(what, sizeof what, "applying %s", store_migrations[v].file);
        if (store_exec(s, store_migrations[v].sql, what, err, errlen) ||
            store_exec(s, pragmas, what, err, errlen) || store_exec(s, "COMMIT", what, err, errlen))
            return STORE_ERROR;
    }
    s->version = store_n_migrations;
    return 0;
}

/* The journal of a store opened for writing: WAL, or a rollback journal for
 * STORE_READWRITE_ROLLBACK. 0, or -1 after the message. */
static int set_journal(store *s, int mode, char *err, size_t errlen)
{
    char mode_s[16] = "";
    const char *journal = mode == STORE_READWRITE_ROLLBACK ? "delete" : "wal";
    sqlite3_stmt *st;
    char pragma[64];
    snprintf(pragma, sizeof pragma, "PRAGMA journal_mode = %s", journal);
    if (sqlite3_prepare_v2(s->db, pragma, -1, &st, NULL) == SQLITE_OK) {
        if (sqlite3_step(st) == SQLITE_ROW)
            snprintf(mode_s, sizeof mode_s, "%s", (const char *)sqlite3_column_text(st, 0));
        sqlite3_finalize(st);
    }
    if (strcmp(mode_s, journal) == 0)
        return 0;
    err_set(err, errlen, "%s: cannot switch to %s mode: %s", s->path,
            mode == STORE_READWRITE_ROLLBACK ? "rollback-journal" : "WAL", sqlite3_errmsg(s->db));
    return -1;
}

int store_open(const char *path, int mode, store **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = check_magic(path, err, errlen);
    if (rc)
        return rc;
    store *s = calloc(1, sizeof *s);
    if (!s) {
        err_set(err, errlen, "%s: out of memory", path);
        return STORE_ERROR;
    }
    s->lock_fd = -1;
    s->readonly = mode != STORE_READWRITE && mode != STORE_READWRITE_ROLLBACK;
    snprintf(s->path, sizeof s->path, "%s", path);
    int flags = s->readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path, &s->db, flags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s: cannot open: %s%s%s%s", path,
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
        err_set(err, errlen, "%s: cannot read: %s%s%s%s", path, sqlite3_errmsg(s->db),
                os_reason(s->db, path));
        int notadb = sqlite3_errcode(s->db) == SQLITE_NOTADB; /* before s is freed */
        store_close(s);
        return notadb ? STORE_REFUSED : STORE_ERROR;
    }
    if (app != STORE_APPLICATION_ID && (app != 0 || objects > 0 || ver != 0)) {
        err_set(err, errlen,
                "%s: a SQLite database of another application (application_id "
                "0x%08llx, %lld schema objects), not a motornet store: refusing to touch it",
                path, (unsigned long long)(app & 0xffffffffLL), objects);
        store_close(s);
        return STORE_REFUSED;
    }
    if (ver > store_n_migrations) {
        err_set(err, errlen,
                "%s: schema version %lld is newer than this motornet's %d: use a "
                "newer motornet",
                path, ver, store_n_migrations);
        store_close(s);
        return STORE_REFUSED;
    }
    s->version = (int)ver;
    if (s->readonly) {
        if (ver == 0) {
            err_set(err, errlen, "%s: an empty database, not a motornet store", path);
            store_close(s);
            return STORE_REFUSED;
        }
        if (mode == STORE_READ_CURRENT && ver < store_n_migrations) {
            /* a store of an older motornet: its readers' queries need the newer views, so it
             * is migrated first (in one transaction, every row kept) where it can be written */
            store_close(s);
            if (access(path, W_OK) != 0) {
                err_set(err, errlen,
                        "%s: schema version %lld is older than this motornet's %d and the file "
                        "cannot be written to migrate it: copy it somewhere writable",
                        path, ver, store_n_migrations);
                return STORE_REFUSED;
            }
            int rc = store_open(path, STORE_READWRITE, out, err, errlen);
            if (rc == 0)
                (*out)->readonly = 1;
            return rc;
        }
        return *out = s, 0;
    }
    if (set_journal(s, mode, err, errlen)) {
        store_close(s);
        return STORE_ERROR;
    }
    /* NORMAL is durable against a crash of the process in WAL mode; see SYNC_INTERVAL for
     * power cuts */
    if ((rc = store_exec(s, "PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;", "setup", err,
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
    sqlite3_stmt *sts[] = {s->claim_pending, s->claim_failed, s->ins_result,   s->ins_curve,
                           s->set_done,      s->set_failed,   s->set_released, s->ins_attempt};
    for (size_t i = 0; i < sizeof sts / sizeof sts[0]; i++)
        sqlite3_finalize(sts[i]);
    if (s->db)
        sqlite3_close(s->db);
    if (s->lock_fd >= 0) {
        /* a clean end leaves no DB.lock behind: removed while still held (store_lock checks
         * that the file it locked is still the one at the path) */
        char lp[1100];
        snprintf(lp, sizeof lp, "%s.lock", s->path);
        unlink(lp);
        close(s->lock_fd); /* drops the fcntl lock */
    }
    free(s->run_ids);
    free(s->run_index);
    free(s->run_next);
    free(s);
}

sqlite3 *store_db(store *s)
{
    return s->db;
}
int store_version(store *s)
{
    return s->version;
}

/* ---------------------------------------------------------------- the runner lock */

static void lock_path(const char *path, char *out, size_t len)
{
    snprintf(out, len, "%s.lock", path);
}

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

/* 1 when fd is still the file at path (a holder that ends removes it, and a runner that
 * opened it before then must not hold a lock on a file nobody else sees). */
static int same_file(int fd, const char *path)
{
    struct stat a, b;
    return fstat(fd, &a) == 0 && stat(path, &b) == 0 && a.st_dev == b.st_dev &&
           a.st_ino == b.st_ino;
}

static int lock_once(store *s, const char *lp, char *err, size_t errlen);

int store_lock(store *s, char *err, size_t errlen)
{
    char lp[1100];
    lock_path(s->path, lp, sizeof lp);
    for (int tries = 0; tries < 100; tries++) {
        int rc = lock_once(s, lp, err, errlen);
        if (rc != 1)
            return rc;
    }
    err_set(err, errlen, "%s: the runner lock keeps being removed under us", lp);
    return STORE_ERROR;
}

/* One try: 0 locked, 1 the file was removed meanwhile (try again), else STORE_*. */
static int lock_once(store *s, const char *lp, char *err, size_t errlen)
{
    int fd = open(lp, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        err_set(err, errlen, "%s: cannot open the runner lock: %s", lp, strerror(errno));
        return STORE_ERROR;
    }
    struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
    if (fcntl(fd, LOCK_SET, &fl) != 0) {
        int e = errno;
        long pid = lock_file_pid(fd);
        close(fd);
        if (e == EACCES || e == EAGAIN) {
            err_set(err, errlen,
                    "%s: another motornet run (pid %ld) is writing this database: "
                    "wait for it to finish or stop it",
                    s->path, pid);
            return STORE_LOCKED;
        }
        err_set(err, errlen, "%s: cannot lock: %s", lp, strerror(e));
        return STORE_ERROR;
    }
    if (!same_file(fd, lp)) {
        close(fd);
        return 1;
    }
    /* the holder's pid, for people; the lock itself is the kernel's */
    char buf[32];
    int n = snprintf(buf, sizeof buf, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, buf, (size_t)n, 0) != n) {
        err_set(err, errlen, "%s: cannot write the runner lock: %s", lp, strerror(errno));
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
        err_set(err, errlen, "%s: reclaiming needs the runner lock", s->path);
        return STORE_ERROR;
    }
    int rc = store_exec(s,
                        "UPDATE realizations SET status = 'pending', runner = NULL, started = NULL "
                        "WHERE status = 'running'",
                        "reclaim", err, errlen);
    return rc ? rc : sqlite3_changes(s->db);
}

/* ---------------------------------------------------------------- helpers of store*.c */

int store_prep(store *s, sqlite3_stmt **st, const char *sql, char *err, size_t errlen)
{
    if (*st) {
        sqlite3_reset(*st);
        sqlite3_clear_bindings(*st);
        return 0;
    }
    if (sqlite3_prepare_v3(s->db, sql, -1, SQLITE_PREPARE_PERSISTENT, st, NULL) != SQLITE_OK)
        return store_sql_fail(s, SQLITE_ERROR, "prepare", err, errlen);
    return 0;
}

void store_bind_text(sqlite3_stmt *st, int i, const char *t)
{
    sqlite3_bind_text(st, i, t, -1, SQLITE_TRANSIENT);
}

void store_bind_real(sqlite3_stmt *st, int i, double x)
{
    if (isfinite(x))
        sqlite3_bind_double(st, i, x);
    else
        sqlite3_bind_null(st, i);
}
