# fig4_perturb_check.yaml - Fig. 4's dipole points at rho_M = 0.061 above the threshold with
# a ten times larger symmetry-breaking amplitude (0.01 l0 instead of 1e-3): the folded state
# and G/G0 must not depend on how the straight compressed segments were nudged.
name: fig4_perturb_check
W: 32
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0.01, 0.0215443469003188, 0.0464158883361278, 0.1]
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
realizations: 2
seed: 1
measure: [linear]
preset: fast
perturb: 0.01
