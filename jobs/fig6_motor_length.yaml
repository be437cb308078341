# fig6_motor_length.yaml - the paper's Fig. 6: G against sigma_M for several <L> = 1/Q at
# kappa = 1e-3, rho_M = 0.061, both motor models; inset active sigma_c(<L>) (first sigma_M
# where G reaches 2 G0), passive from the ramps of fig3_passive_length.
name: fig6_motor_length
W: 32
Q: [0.333333333333333, 0.25, 0.166666666666667, 0.1]
kappa: 1e-3
rho_M: 0.061
f0: {logspace: [1e-3, 1e-1, 7]}
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 2
seed: 1
measure: [linear]
preset: fast
