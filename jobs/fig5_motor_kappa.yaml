# fig5_motor_kappa.yaml - the paper's Fig. 5: G against sigma_M = rho_M f0 for several kappa
# at Q = 1/4, rho_M = 0.061, both motor models; the inset's active sigma_c(kappa) is the first
# sigma_M where the mean G reaches 2 G0 (tools/plot_figures.py), the passive one comes from
# the ramps of fig2_passive_kappa (a job applies one list of measurements to all its points,
# so ramping the passive points here would ramp every active one too).
name: fig5_motor_kappa
W: 32
Q: 0.25
kappa: [1e-4, 1e-3, 1e-2, 1e-1]
rho_M: 0.061
f0: {logspace: [1e-4, 1, 9]}
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 2
seed: 1
measure: [linear]
preset: fast
