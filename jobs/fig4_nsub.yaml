# fig4_nsub.yaml - does the complete folding of dipole motor segments survive finer
# filaments? Fig. 4's rho_M = 0.061 series (kappa = 1e-3, Q = 1/4) at n_sub = 2 (the paper),
# 4 and 8 bonds per segment; the segment's buckling load is 4 kappa n^2 sin^2(pi/2n):
# 8, 9.37, 9.76 kappa.
name: fig4_nsub
W: 32
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0.005, 0.01, 0.02, 0.05]
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
n_sub: [2, 4, 8]
realizations: 2
seed: 1
measure: [linear]
preset: fast
