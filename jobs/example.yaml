# example.yaml - every key of a motornet job file, with its default.
# Run it with `motornet run jobs/example.yaml`; check it first with `motornet validate`.
# Units: lengths in l0 (lattice spacing), forces in mu (stretch modulus). docs/CAMPAIGNS.md
# describes the format, the store and example queries.
#
# Each network parameter below (W, Q, kappa, rho_M, f0, motor, motor_span, n_sub) is an axis
# of the grid, written as one value, a list of values, or a range:
#   {logspace: [a, b, n]}  n values from a to b evenly spaced in log (a, b > 0: the values
#                          themselves, not exponents)
#   {linspace: [a, b, n]}  n values from a to b evenly spaced
#   {times: AXIS, values: [...]} (or logspace, linspace instead of values)
#                          multiples of another of Q, kappa, rho_M, f0 at the same point, e.g.
#                          f0: {times: kappa, values: [0.5, 5, 50]} gives f0 = 0.5 kappa, ...
#                          for each kappa (every value of AXIS must be > 0); each f0 is
#                          checked against its range at its multiple's position
# Computed values are rounded to 15 significant digits (1e-4, not 1.0000000000000002e-4).
# The grid is the Cartesian product of the axes; a `zip` group varies together instead.

# Campaign name: the key of the campaign in the database (default: the file's base name).
# Resubmitting a job of the same name adds only the points and realizations that are new.
name: example

# Lattice side (vertices per side), even, 8 <= W <= 4096 (default 16).
W: 16

# Dilution: probability that a lattice segment is removed, 0 <= Q < 1 (default 0.25);
# the mean filament length is 1/Q.
Q: 0.25

# Bending rigidity kappa >= 0, in mu l0^2 (default 1e-3).
kappa: {logspace: [1e-4, 1e-2, 3]}

# Motor density rho_M >= 0, motors per unit area (default 0: passive).
rho_M: [0, 0.061]

# Force per motor, 0 <= f0 <= 1 in units of mu (default 0). The motor stress is
# sigma_M = rho_M * f0. In units of kappa (the buckling onset scales with it):
# f0: {times: kappa, values: [0, 10]}
f0: [0, 0.01]

# Motor model: dipole (the paper's Eq. 2, default) or restlength (shortened rest lengths).
motor: dipole

# Motor span: which two crosslinks a motor joins. strand (default for a job with motors): two
# consecutive crosslinks of one filament, m >= 1 segments apart; segment: the two ends of one
# lattice segment, a span of exactly l0 (MODEL.md "Motor span", docs/MODEL_CHOICES.md; a job
# without motors keeps segment). [segment, strand] compares the two on the same networks;
# summary, status and point_summary show it in the column motor_span. A campaign made with
# segment before strand was the default names `motor_span: segment` (docs/CAMPAIGNS.md).
motor_span: strand

# Bonds per lattice segment, 1 <= n_sub <= 64 (default 2, the paper's one mid-node).
n_sub: 2

# Axes that vary together (equal lengths); each group counts as one axis of the product.
# Here every motor density comes with its force: (0, 0) and (0.061, 0.01).
zip: [[rho_M, f0]]

# Realizations per point (default 1), 1 <= realizations <= 1000000. Realization i of every
# point with the same W and Q runs on the same network (common random numbers). A rule instead
# of a count (docs/ADAPTIVE.md): {min: 4, max: 32, target: 0.1, of: G_G0}
# samples until the mean's relative standard error is 10 %; {min: 4, max: 6} until 4 are
# done, replacing a failed realization by the next seed (at most 6 seeds). A rule's
# `group: [motor_span]` (any axes) grows the points that differ only in those axes together:
# they get the same realization indices, so paired comparisons keep every network.
realizations: 4

# Campaign seed, an integer >= 0 (default 1). A realization's seed derives from the campaign
# seed, W, Q and the realization index only.
seed: 1

# What to measure (default [linear]): any of
#   linear     G (exact linear response), G_fd (finite differences), G0 (no motors), G_aff
#   ramp       the strain ramp (rows in table `curves`) and sigma_c
#   nonaffine  the non-affinity Gamma
#   sigma_c    the critical stress (implies linear and ramp)
measure: [linear, nonaffine]

# The strain ramp (used when measuring ramp or sigma_c): gamma from min to max in `steps`
# steps, log or lin spacing (log needs min > 0); sigma_c is where K reaches
# sigma_c_factor * G0 (> 1).
ramp: {min: 0.001, max: 1.0, steps: 20, spacing: log, sigma_c_factor: 2}

# Relaxer settings: a preset (fast: ftol 1e-8, no G_fd; accurate: ftol 1e-10, G_fd; see
# docs/ACCURACY.md), then any
# of the explicit settings below on top of it, whatever the order of the two keys.
preset: accurate
# The relaxer's method and budget (method, max_iter, max_seconds, fallback) are not part of
# the points: a larger budget or another method reruns the failed realizations of the same
# points (docs/CAMPAIGNS.md, "Failures"); ftol is part of them.
relax:
  method: newton     # a relaxer name (default newton; `motornet realize --help` lists them)
  ftol: 1e-9         # stop when the largest force on a node is below ftol (mu)
  max_iter: 0        # iterations per relaxation, 0 for the method's own default
  max_seconds: 0     # wall-time budget per realization in seconds, 0 for none
  fallback: newton   # a relaxation by another method stopped on its budget (max_iter,
                     # no_progress) goes on with newton; none: it stops there

# Amplitude of the seeded symmetry-breaking displacement of every node, 0 <= perturb <= 0.1
# in l0 (default 1e-3).
perturb: 1e-3

# Memory limit per realization in GB (default: half of the machine's memory over the threads
# of the run). A job whose largest network is estimated above it is refused before anything
# runs; `motornet run --max-memory GB` overrides it. Not part of the points.
# max_memory: 4
