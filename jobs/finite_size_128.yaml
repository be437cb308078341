# finite_size_128.yaml - the W = 128 strand headline points of finite_size_paper.yaml
# (rho_M = 0.061, f0 = 0.01 and 0.00464; the same networks as every other W = 128 job of seed
# 1, since a realization's seed depends on W, Q and its index only), in the shipped store
# with the W = 64 campaigns (about 0.5-1 CPU hour a realization at nice 19): resume it with
#   build/motornet run jobs/finite_size_128.yaml --db docs/data/figures.db
# Same settings as the paper jobs: fast preset, trust relaxer.
name: finite_size_128
W: 128
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0.01, 0.00464158883361278]
motor: dipole
motor_span: strand
realizations: 8
seed: 1
measure: [linear]
preset: fast
relax: {method: trust}
