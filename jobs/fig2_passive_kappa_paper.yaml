# fig2_passive_kappa_paper.yaml - jobs/fig2_passive_kappa.yaml at the paper's size (issue 12):
# W = 64 (W^2 = 4096, inside the paper's 3000-8000), 8 done realizations a point, the fast preset
# of docs/ACCURACY.md (ftol 1e-8, no G_fd). `make figures SCALE=paper` runs it into
# docs/data/figures.db; docs/REPRODUCTION.md reads it.
name: fig2_passive_kappa_paper
W: 64
Q: 0.25
kappa: {logspace: [1e-5, 1e-1, 9]}
# 8 done a point: a failed realization (a cap, a stall) is replaced by the next seed; at most
# 12 seeds, so a point where more than 4 fail ends short (motornet status shows it)
realizations: {min: 8, max: 12, batch: 1}
seed: 1
measure: [linear, ramp]
ramp: {min: 0.001, max: 1.0, steps: 16, spacing: log, sigma_c_factor: 2}
preset: fast
# newton, the relaxer these passive points of docs/data/figures.db were made with (the same
# cost as trust on passive networks); without it they would be new points
relax: {method: newton}
