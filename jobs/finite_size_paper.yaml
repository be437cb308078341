# finite_size_paper.yaml - the headline points of the reproduction at W = 32 and 96 (issue 12):
# kappa = 1e-3, Q = 1/4, dipole motors at rho_M = 0.061 and 0.12 with sigma_M = rho_M f0 ~ 3e-4
# and 6e-4 (f0 on Fig. 4's grid: 0.00464 and 0.01 at rho_M = 0.061, 0.00215 and 0.00464 at
# 0.12; the product of the two lists, as a job has no zip with repeated values), both spans; the passive G0 of kappa = 1e-3 is every realization's motor-free
# twin. The W = 64 rows are the same points of fig4_motor_density_paper and
# fig4_motor_density_strand_paper (a realization's seed depends on W, Q and its index only, so
# they are the same networks); docs/REPRODUCTION.md's finite-size query joins the three sizes.
# Same settings as the paper jobs: fast preset, trust relaxer.
name: finite_size_paper
W: [32, 96]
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
