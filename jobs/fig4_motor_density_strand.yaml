# fig4_motor_density_strand.yaml - jobs/fig4_motor_density.yaml with motor_span: strand
# (docs/MODEL.md "Motor span": a motor joins two consecutive crosslinks of a filament, m >= 1
# segments apart), as its own campaign so that the segment figures stay as they are; the
# same seeds, so the same networks. Issue 10's (model, span) comparison reads both.
# 4 realizations: the collapse of G/G0 on sigma_M is decided on these points.
name: fig4_motor_density_strand
W: 32
Q: 0.25
kappa: 1e-3
rho_M: [0.01, 0.03, 0.061, 0.12]
f0: {logspace: [1e-3, 1e-1, 7]}
motor: [dipole, restlength]
motor_span: strand
realizations: 4
seed: 1
measure: [linear]
preset: fast
