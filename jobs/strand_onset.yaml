# strand_onset.yaml - a first look at the motor span (docs/MODEL.md "Motor span"): dipole
# motors at rho_M = 0.061, kappa = 1e-3, W = 32 on segments and on strands of the same networks,
# f0 from 1 to 10 kappa, where the segment span has its threshold (8 kappa at n_sub = 2) and
# strands of m = 2..4 segments buckle at 2.3, 1.1 and 0.6 kappa (docs/MODEL_CHOICES.md).
# 16 realizations: 39 CPU s, 52 s wall on 2 threads (docs/REPRODUCTION.md, "Motor span").
name: strand_onset
W: 32
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [1e-3, 2e-3, 5e-3, 1e-2]
motor: dipole
motor_span: [segment, strand]
realizations: 2
seed: 1
measure: [linear]
preset: fast
