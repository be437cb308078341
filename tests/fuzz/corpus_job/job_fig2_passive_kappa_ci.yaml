# fig2_passive_kappa_ci.yaml - fig2_passive_kappa.yaml small enough for make check (W = 16,
# one realization, a 5-step ramp): tests/check_figures.sh fits log G vs log kappa on it.
name: fig2_passive_kappa_ci
W: 16
Q: 0.25
kappa: {logspace: [1e-5, 1e-1, 5]}
realizations: 1
seed: 1
measure: [linear, ramp]
ramp: {min: 0.01, max: 0.5, steps: 5, spacing: log, sigma_c_factor: 2}
