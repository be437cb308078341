# fig2_passive_kappa.yaml - the paper's Fig. 2: passive differential modulus K(sigma) along a
# strain ramp for kappa from 1e-5 to 1e-1 at Q = 1/4; the inset G(kappa) against G_aff comes
# from the same rows (G, G_aff). Also the passive sigma_c(kappa) of Fig. 5's inset.
# W = 32 (W^2 = 1024, below the paper's 3000-8000): W = 64 ramps did not fit the session's
# budget (docs/REPRODUCTION.md gives the cost). tools/figures.sh runs it.
name: fig2_passive_kappa
W: 32
Q: 0.25
kappa: {logspace: [1e-5, 1e-1, 9]}
realizations: 3
seed: 1
measure: [linear, ramp]
ramp: {min: 0.001, max: 1.0, steps: 16, spacing: log, sigma_c_factor: 2}
