# fig4_motor_density.yaml - the paper's Fig. 4: G/G0 against the force per motor f0 for
# several motor densities rho_M at kappa = 1e-3, Q = 1/4, for both motor models; the inset
# (G/G0 against sigma_M = rho_M f0) is the same rows. G0 is the motor-free twin of each
# realization (same seed, same network).
# fast preset (ftol 1e-6 at fd45b34, where docs/REPRODUCTION.md was run; 1e-8 since f2d635b):
# G agreed with ftol 1e-10 to 1e-5 relative at a tenth of the cost
# (folded motors need many Newton iterations to reach 1e-10).
name: fig4_motor_density
W: 32
Q: 0.25
kappa: 1e-3
rho_M: [0.01, 0.03, 0.061, 0.12]
f0: {logspace: [1e-3, 1e-1, 7]}
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 4
seed: 1
measure: [linear]
preset: fast
