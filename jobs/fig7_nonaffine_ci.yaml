# fig7_nonaffine_ci.yaml - fig7_nonaffine.yaml small enough for make check: Gamma passive
# against dipole motors above threshold (rho_M = 0.061, f0 = 0.02).
name: fig7_nonaffine_ci
W: 16
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.061]
f0: [0, 0.02]
zip: [[rho_M, f0]]
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 2
seed: 1
measure: [linear, nonaffine]
preset: fast
