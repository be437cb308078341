# fig7_nonaffine_strand_paper.yaml - jobs/fig7_nonaffine_strand.yaml at the paper's size: W = 64,
# 32 done realizations a point (claim 13's robust statistics rest on 32 networks), dipole motors
# (the default model), motor_span: strand. The fast preset of
# docs/ACCURACY.md (ftol 1e-8, no G_fd) with the trust relaxer: 2-5x faster than newton on
# these folding networks at W = 64 (docs/PERFORMANCE.md). `make figures SCALE=paper` runs it
# into docs/data/figures.db; docs/REPRODUCTION.md reads it.
name: fig7_nonaffine_strand_paper
W: 64
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.061]
f0: [0, 0.01]
zip: [[rho_M, f0]]
motor: dipole
motor_span: strand
# 32 done a point, run in batches of 4: a failed realization (a cap, a stall) is replaced by the
# next seed; at most 40 seeds, so a point where more than 8 fail ends short (motornet status
# shows it)
realizations: {min: 32, max: 40, batch: 4}
seed: 1
measure: [linear, nonaffine]
preset: fast
relax: {method: trust}
