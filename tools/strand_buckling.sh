#!/bin/sh
# strand_buckling.sh - builds tools/strand_buckling.c against the library and prints the
# buckling and folding loads of one strand of m = 1..4 segments under a dipole at n_sub = 2
# and 4 (kappa = 1e-3), the table of docs/MODEL_CHOICES.md. Run from the repository root
# after `make`.
set -e
mkdir -p build/tools
cc -std=c11 -O2 -g -Wall -Wextra -Werror -D_XOPEN_SOURCE=700 -Iinclude -I/usr/include/suitesparse \
    -fopenmp tools/strand_buckling.c build/libmotornet.a -lgsl -lgslcblas -lcholmod -lm \
    -o build/tools/strand_buckling
build/tools/strand_buckling 1e-3 2 4
