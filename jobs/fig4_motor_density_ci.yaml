# fig4_motor_density_ci.yaml - fig4_motor_density.yaml small enough for make check: f0 below
# (0.003) and above (0.02) the dipole threshold ~8 kappa, two densities, both models.
name: fig4_motor_density_ci
W: 16
Q: 0.25
kappa: 1e-3
rho_M: [0.03, 0.061]
f0: [0.003, 0.02]
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 1
seed: 1
measure: [linear]
preset: fast
