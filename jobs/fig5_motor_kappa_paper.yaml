# fig5_motor_kappa_paper.yaml - jobs/fig5_motor_kappa.yaml at the paper's size (issue 12): W =
# 64, 8 done realizations a point, dipole motors (the default model), motor_span: segment
# (named). The fast preset of docs/ACCURACY.md (ftol 1e-8, no G_fd) with the trust relaxer:
# 2-5x faster than newton on these folding networks at W = 64 (docs/PERFORMANCE.md). `make
# figures SCALE=paper` runs it into docs/data/figures.db; docs/REPRODUCTION.md reads it.
name: fig5_motor_kappa_paper
W: 64
Q: 0.25
kappa: [1e-4, 1e-3, 1e-2, 1e-1]
rho_M: 0.061
f0: {logspace: [1e-4, 1, 9]}
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
# 8 done a point: a failed realization (a cap, a stall) is replaced by the next seed; at most
# 12 seeds, so a point where more than 4 fail ends short (motornet status shows it)
realizations: {min: 8, max: 12, batch: 1}
seed: 1
measure: [linear]
preset: fast
relax: {method: trust}
