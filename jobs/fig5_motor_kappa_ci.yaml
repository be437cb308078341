# fig5_motor_kappa_ci.yaml - fig5_motor_kappa.yaml small enough for make check: at
# kappa = 1e-3 f0 = 0.003 is below the dipole threshold and 0.02 above it; at kappa = 1e-4
# both are above (the threshold moves with kappa). tests/check_figures.sh asserts that.
name: fig5_motor_kappa_ci
W: 16
Q: 0.25
kappa: [1e-4, 1e-3]
rho_M: 0.061
f0: [0.003, 0.02]
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 2
seed: 1
measure: [linear]
preset: fast
