#!/bin/sh
# strand_buckling.sh - builds tools/strand_buckling.c (the Makefile's rule) and prints the
# buckling and folding loads of one strand of m = 1..4 segments under a dipole at n_sub = 2
# and 4 (kappa = 1e-3), the table of docs/MODEL_CHOICES.md. Run from the repository root.
set -e
make --no-print-directory -s build/tools/strand_buckling
build/tools/strand_buckling 1e-3 2 4
