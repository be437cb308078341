# finite_size_128.yaml - the headline points of finite_size_paper.yaml at W = 128 (the same
# networks as every other W = 128 job of seed 1, since a realization's seed depends on W, Q and
# its index only), in the shipped store with the W = 64 campaigns: kappa = 1e-3, Q = 1/4,
# dipole motors at rho_M = 0.061 and 0.12, f0 on Fig. 4's grid, both spans. A realization
# took 14 s to 57 min of wall time on this 2-core machine at nice 19 beside other work
# (segment at low f0 least, strand at f0 = 0.01 most); resume with
#   build/motornet run jobs/finite_size_128.yaml --db docs/data/figures.db
# Same settings as the paper jobs: fast preset, trust relaxer.
name: finite_size_128
W: 128
Q: 0.25
kappa: 1e-3
rho_M: [0.061, 0.12]
f0: [0.00215443469003188, 0.00464158883361278, 0.01]
motor: dipole
motor_span: [segment, strand]
realizations: 8
seed: 1
measure: [linear]
preset: fast
relax: {method: trust}
