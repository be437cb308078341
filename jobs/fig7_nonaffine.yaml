# fig7_nonaffine.yaml - the paper's Fig. 7: non-affinity Gamma of a small shear increment,
# passive against rho_M = 0.061, f0 = 1e-2 (above the dipole threshold ~8 kappa), at
# kappa = 1e-3, Q = 1/4, both motor models. The pictures come from `motornet draw --field`
# on realization 0's network (tools/figures.sh).
name: fig7_nonaffine
W: 32
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.061]
f0: [0, 0.01]
zip: [[rho_M, f0]]
motor: [dipole, restlength]
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 4
seed: 1
measure: [linear, nonaffine]
preset: fast
