# quick.yaml - the default campaign of `make run`: motor stiffening of a floppy network
# (W = 16, Q = 0.25, kappa = 1e-3) as f0 crosses the dipole threshold near 8 kappa.
# Finishes in about a minute on 2 cores. docs/CAMPAIGNS.md explains every key.
name: quick
W: 16
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.061]
f0: [0, 0.004, 0.008, 0.012, 0.02]
realizations: 4
seed: 1
measure: [linear]
