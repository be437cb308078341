/* export.h - a network state for LAMMPS (and OVITO): `motornet realize --export-lammps FILE`.
 * See docs/LAMMPS.md for the file formats, the styles and the conventions that link LAMMPS's
 * output (pe, pxy) to motornet's energy and stress. This is application code: it writes files. */
#ifndef MOTORNET_EXPORT_H
#define MOTORNET_EXPORT_H

#include <stddef.h>

#include "net.h"

/* Writes the state pos (2 n_nodes) of n at shear gamma as
 *   path         a LAMMPS data file (atom_style angle, 2D triclinic box, tilt xy = gamma Ly
 *                reduced into [-Lx/2, Lx/2] when larger; positions wrapped into the box with
 *                image flags that make the bonds continuous);
 *   path.in      a LAMMPS input that reads it with the matching styles and coefficients and,
 *                with `run 0`, prints one line "MOTORNET_LAMMPS pe <E> pxy <pxy>", where
 *                E = motornet's total energy and pxy = -sigma;
 *   path.table   only for dipole motors: the tabulated motor bond f0 sqrt(r^2 + eps^2).
 * Returns 0, or -1 with a message naming the file or the offending input in err. */
int export_lammps(const net *n, const double *pos, double gamma, const char *path, char *err,
                  size_t errlen);

/* The --export-lammps plumbing of `motornet realize --no-relax`: builds the network of p,
 * puts it in the evaluated state (built state moved affinely to gamma plus perturb * noise,
 * net_initial_state) and exports it to path as export_lammps does. Returns 0, or -1 with a
 * message in err. */
int export_lammps_realization(const net_params *p, double gamma, double perturb, const char *path,
                              char *err, size_t errlen);

/* The name of the LAMMPS input beside a data file path ("path.in") in buf; returns buf, or
 * NULL if it does not fit. */
char *export_lammps_input_path(const char *path, char *buf, size_t buflen);

#endif
