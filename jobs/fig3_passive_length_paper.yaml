# fig3_passive_length_paper.yaml - jobs/fig3_passive_length.yaml at the paper's size: W = 64,
# 8 done realizations a point, the fast preset (see fig2_passive_kappa_paper.yaml).
name: fig3_passive_length_paper
W: 64
Q: [0.333333333333333, 0.25, 0.166666666666667, 0.1, 0.05]
kappa: 1e-3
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
