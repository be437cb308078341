/* cli_report.c - `motornet report --db FILE [CAMPAIGN ...] --out DIR`: a store as static web
 * pages. The pages are drawn by the Python module motornet.report (src/python), because its
 * plots are those of tools/plot_campaign.py (matplotlib), one plotting code for both; this
 * command only finds the interpreter and the package and hands the arguments over. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* Where the package and the interpreter are; the Makefile sets both (the source tree's
 * src/python and the Python that has Debian's matplotlib). */
#ifndef MOTORNET_PYDIR
#define MOTORNET_PYDIR "src/python"
#endif
#ifndef MOTORNET_PYTHON
#define MOTORNET_PYTHON "python3"
#endif

int cmd_report(int argc, char **argv)
{
    const char *python = getenv("MOTORNET_PYTHON");
    if (!python || !*python)
        python = MOTORNET_PYTHON;
    const char *old = getenv("PYTHONPATH");
    size_t len = strlen(MOTORNET_PYDIR) + (old ? strlen(old) + 1 : 0) + 1;
    char *path = malloc(len);
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (!path || n <= 0) {
        cli_error("report", "cannot find its own program or memory");
        free(path);
        return 1;
    }
    self[n] = '\0';
    snprintf(path, len, "%s%s%s", MOTORNET_PYDIR, old ? ":" : "", old ? old : "");
    /* the module draws pictures with this very program (motornet draw --db) */
    if (setenv("PYTHONPATH", path, 1) || setenv("MOTORNET", self, 1)) {
        cli_error("report", "%s", strerror(errno));
        free(path);
        return 1;
    }
    free(path);
    char **args = calloc((size_t)argc + 3, sizeof *args);
    if (!args)
        return 1;
    args[0] = (char *)python;
    args[1] = "-m";
    args[2] = "motornet.report";
    for (int i = 1; i < argc; i++)
        args[i + 2] = argv[i];
    execvp(python, args);
    cli_error("report",
              "cannot run %s (%s): the report needs Python 3 with matplotlib (make deps installs "
              "it; MOTORNET_PYTHON names another interpreter)",
              python, strerror(errno));
    free(args);
    return 1;
}
