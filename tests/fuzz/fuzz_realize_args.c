/* fuzz_realize_args.c - libFuzzer target: `motornet realize`'s argument parsing only (the
 * shared option table of realize_opts.h plus realize's own rows, opts_parse and
 * realize_opts_finish), on an argv made from the input: arguments separated by NUL or
 * newline bytes. Nothing is built or relaxed. Parsing either accepts (then the parameters
 * pass the model's checks) or refuses with status 2; never a crash or a leak.
 * The parser's messages go to stderr: tests/fuzz/run.sh passes -close_fd_mask=2 (libFuzzer and
 * the sanitizers keep their own copy of stderr). Build and run: make fuzz (docs/RELIABILITY.md). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "realize_opts.h"

#define MAX_ARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = 0;
    char *argv[MAX_ARGS + 1];
    int argc = 0;
    argv[argc++] = "realize";
    char *p = buf, *end = buf + size;
    while (p <= end && argc < MAX_ARGS) {
        char *q = p;
        while (q < end && *q && *q != '\n')
            q++;
        *q = 0;
        argv[argc++] = p;
        p = q + 1;
    }
    argv[argc] = NULL;

    realize_opts o;
    realize_opts_init(&o);
    int json = 0, field = 0, help = 0;
    double max_memory_gb = 0;
    const char *export_path = NULL;
    opt opts[REALIZE_OPTS_MAX];
    int n_opts = realize_opts_table(&o, opts);
    const opt own[] = { /* cmd_realize's own rows (cli_realize.c) */
        {"--export-lammps", OPT_TEXT, &export_path, "write FILE, FILE.in (and FILE.table)", NULL, NULL},
        {"--field", OPT_FLAG, &field, "include the non-affine field in the JSON", NULL, NULL},
        {"--json", OPT_FLAG, &json, "JSON on stdout (the only output format)", NULL, NULL},
        {"--max-memory", OPT_DOUBLE, &max_memory_gb, "memory limit (GB)", NULL, NULL},
        {"--help", OPT_FLAG, &help, "this text", NULL, NULL},
    };
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
        opts[n_opts++] = own[k];
    if (n_opts > REALIZE_OPTS_MAX)
        abort();
    int rc = opts_parse("realize", opts, n_opts, argc, argv);
    if (rc != 0 && rc != 2)
        abort();
    if (rc == 0 && !help) {
        rc = realize_opts_finish(&o, "realize", "linear");
        if (rc != 0 && rc != 2)
            abort();
        if (rc == 0) { /* accepted: what realize_run would get must pass the model's checks */
            char err[256];
            if (realize_params_check(&o.p, err, sizeof err) != 0)
                abort();
        }
    }
    free(buf);
    return 0;
}
