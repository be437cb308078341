/* canon.c - the canonical text of a point, its hash, the seeds of its realizations and the
 * settings JSON (canon.h): everything that must give the same bytes on every machine. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "names.h"

uint64_t canon_fnv1a64(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

uint64_t canon_splitmix64(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

char *canon_format_double(double x, char *buf, size_t len)
{
    if (x == 0) { /* one form for +0 and -0 */
        snprintf(buf, len, "0");
        return buf;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return buf;
}

uint64_t canon_seed(uint64_t campaign_seed, int W, double Q, int idx)
{
    char q[32], text[128];
    canon_format_double(Q, q, sizeof q);
    int n = snprintf(text, sizeof text, "seed=%llu;W=%d;Q=%s;idx=%d",
                     (unsigned long long)campaign_seed, W, q, idx);
    return canon_splitmix64(canon_fnv1a64(text, (size_t)n)) & 0x7fffffffffffffffULL;
}

void canon_hex64(uint64_t h, char out[17])
{
    snprintf(out, 17, "%016llx", (unsigned long long)h);
}

const char *canon_measure_text(unsigned m, char *buf, size_t len)
{
    buf[0] = 0;
    for (int i = 0; i < MEASURE_N_SINGLE; i++)
        if (m & measure_flags[i]) {
            size_t l = strlen(buf);
            snprintf(buf + l, len - l, "%s%s", l ? "+" : "", measure_names[i]);
        }
    return buf;
}

typedef struct {
    const char *key;
    char val[40];
} kv;

static int kv_cmp(const void *a, const void *b)
{
    return strcmp(((const kv *)a)->key, ((const kv *)b)->key);
}

void canon_point_text(const realize_params *p, char *buf, size_t len, char hash[17])
{
    kv f[24];
    int n = 0;
#define KV_D(k, x) (f[n].key = (k), canon_format_double((x), f[n].val, sizeof f[n].val), n++)
#define KV_I(k, x) (f[n].key = (k), snprintf(f[n].val, sizeof f[n].val, "%d", (x)), n++)
#define KV_S(k, x) (f[n].key = (k), snprintf(f[n].val, sizeof f[n].val, "%s", (x)), n++)
    KV_I("W", p->net.W);
    KV_D("Q", p->net.Q);
    KV_D("kappa", p->net.kappa);
    KV_D("rho_m", p->net.rho_m);
    KV_D("f0", p->net.f0);
    KV_S("motor", motor_name(p->net.motor));
    KV_I("n_sub", p->net.n_sub);
    /* The span joins the canonical text only when it is not the span every point had before
     * it existed, so existing stores' point hashes stay what they were. */
    if (p->net.span != MOTOR_SPAN_SEGMENT)
        KV_S("motor_span", span_name(p->net.span));
    KV_D("motor_eps", p->net.motor_eps);
    KV_D("perturb", p->perturb);
    /* The tolerance defines the equilibrium; the relaxer's budget (canon_budget_keys) only
     * how it is reached, so it stays out: a larger budget or another method retries the same
     * point (canon_point_relax records what each attempt used). */
    KV_D("ftol", p->ftol);
    f[n].key = "measure";
    canon_measure_text(p->measure, f[n].val, sizeof f[n].val);
    n++;
    if (p->measure & MEASURE_LINEAR)
        KV_D("fd_dgamma", p->fd_dgamma);
    if (p->measure & MEASURE_RAMP) {
        KV_D("ramp_min", p->ramp_min);
        KV_D("ramp_max", p->ramp_max);
        KV_I("ramp_steps", p->ramp_steps);
        KV_S("ramp_spacing", p->ramp_log ? "log" : "lin");
        KV_D("sigma_c_factor", p->sigma_c_factor);
    }
#undef KV_D
#undef KV_I
#undef KV_S
    qsort(f, (size_t)n, sizeof f[0], kv_cmp);
    size_t used = 0;
    buf[0] = 0;
    for (int i = 0; i < n && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s=%s;", f[i].key, f[i].val);
    canon_hex64(canon_fnv1a64(buf, strlen(buf)), hash);
}

const char *const canon_budget_keys[] = {"fallback", "max_iter", "max_seconds", "method", NULL};

void canon_identity_text(const char *canonical, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = 0;
    for (const char *k = canonical; *k;) {
        const char *end = strchr(k, ';');
        size_t kl = strcspn(k, "="), pl = end ? (size_t)(end - k) + 1 : strlen(k);
        int budget = 0;
        for (int i = 0; canon_budget_keys[i] && !budget; i++)
            budget = kl == strlen(canon_budget_keys[i]) && !strncmp(k, canon_budget_keys[i], kl);
        if (!budget && used + pl < len) {
            memcpy(buf + used, k, pl);
            buf[used += pl] = 0;
        }
        k += pl;
    }
}

void canon_point_relax(const realize_params *p, char *buf, size_t len)
{
    char a[32], g[32];
    int n = snprintf(buf, len,
                     "{\"method\":\"%s\",\"max_iter\":%d,\"max_seconds\":%s,\"fallback\":\"%s\"",
                     p->method, p->max_iter,
                     canon_format_double(p->max_seconds > 0 ? p->max_seconds : 0, a, sizeof a),
                     fallback_names[p->fallback != 0]);
    /* g_rtol only where the rule is on: the settings of the attempts before it existed (and
     * of every attempt with the rule off) keep their text, so a store's realizations are
     * claimed again only where the settings did change */
    if (n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, p->g_rtol > 0 ? ",\"g_rtol\":%s}" : "}",
                 canon_format_double(p->g_rtol, g, sizeof g));
}

void canon_point_settings(const realize_params *p, char *buf, size_t len)
{
    char a[32], b[32], d[32], e[32], m[40];
    int n = snprintf(buf, len, "{\"measure\":\"%s\",\"perturb\":%s,\"relax\":{\"ftol\":%s}",
                     canon_measure_text(p->measure, m, sizeof m),
                     canon_format_double(p->perturb, a, sizeof a),
                     canon_format_double(p->ftol, b, sizeof b));
    if (n < 0 || (size_t)n >= len)
        return;
    if (p->measure & MEASURE_RAMP)
        n += snprintf(buf + n, len - (size_t)n,
                      ",\"ramp\":{\"min\":%s,\"max\":%s,\"steps\":%d,\"spacing\":\"%s\","
                      "\"sigma_c_factor\":%s}",
                      canon_format_double(p->ramp_min, a, sizeof a),
                      canon_format_double(p->ramp_max, b, sizeof b), p->ramp_steps,
                      p->ramp_log ? "log" : "lin",
                      canon_format_double(p->sigma_c_factor, d, sizeof d));
    if ((size_t)n < len)
        snprintf(buf + n, len - (size_t)n, ",\"motor_eps\":%s}",
                 canon_format_double(p->net.motor_eps, e, sizeof e));
}
