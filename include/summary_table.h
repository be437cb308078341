/* summary_table.h - the table of point means that run prints at its end and summary prints for
 * a store: one row per point (its id, parameters with the motor span, n, n_unstable, G and G/G0
 * with standard errors), ordered by the parameters, as aligned text or as CSV. */
#ifndef MOTORNET_SUMMARY_TABLE_H
#define MOTORNET_SUMMARY_TABLE_H

#include <stdio.h>

#include "store.h"

enum {
    TABLE_CAMPAIGN = 1u << 0, /* a first column with the campaign's name */
    TABLE_CSV = 1u << 1       /* CSV (full precision, NULL as an empty field), not text */
};

/* Prints the rows of q (store_run_summary or store_summary) to f: at most max_rows points
 * (0: all) with a line for the rest, then, in text, how many unstable realizations the means
 * leave out. Columns are as wide as their widest value. Returns the number of points, or -1
 * with the message on stderr (prog: the command's name). */
int summary_table_print(FILE *f, store_rows *q, unsigned flags, int max_rows, const char *prog);

#endif
