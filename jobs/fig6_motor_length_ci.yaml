# fig6_motor_length_ci.yaml - fig6_motor_length.yaml small enough for make check.
name: fig6_motor_length_ci
W: 16
Q: [0.25, 0.1]
kappa: 1e-3
rho_M: 0.061
f0: [0.003, 0.02]
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 1
seed: 1
measure: [linear]
preset: fast
