# fig5_motor_kappa_strand.yaml - jobs/fig5_motor_kappa.yaml with motor_span: strand
# (docs/MODEL.md "Motor span": a motor joins two consecutive crosslinks of a filament, m >= 1
# segments apart), as its own campaign so that the segment figures stay as they are; the
# same seeds, so the same networks. Issue 10's (model, span) comparison reads both.
name: fig5_motor_kappa_strand
W: 32
Q: 0.25
kappa: [1e-4, 1e-3, 1e-2, 1e-1]
rho_M: 0.061
f0: {logspace: [1e-4, 1, 9]}
motor: [dipole, restlength]
motor_span: strand
realizations: 2
seed: 1
measure: [linear]
preset: fast
