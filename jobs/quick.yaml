# quick.yaml - the default campaign of `make run`: motor stiffening of a floppy network.
# W = 16, Q = 0.25, kappa = 1e-3 (bending dominated), rho_M = 0.061 motors per unit area, and
# f0 across the dipole threshold near the buckling load of a segment, 8 kappa = 0.008: G/G0
# stays at 1 below it and rises above it. f0 = 0 is the passive network itself.
# 16 CPU seconds: 9 s of wall time on 2 idle cores, 20 s on a loaded machine (2-core AMD
# EPYC, `time ./build/motornet run jobs/quick.yaml --db /tmp/q.db`). docs/CAMPAIGNS.md explains
# every key.
name: quick
W: 16
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0, 0.004, 0.008, 0.012, 0.016, 0.02, 0.03]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 8
seed: 1
measure: [linear]
