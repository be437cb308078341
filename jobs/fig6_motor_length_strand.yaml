# fig6_motor_length_strand.yaml - jobs/fig6_motor_length.yaml with motor_span: strand
# (docs/MODEL.md "Motor span": a motor joins two consecutive crosslinks of a filament, m >= 1
# segments apart), as its own campaign so that the segment figures stay as they are; the
# same seeds, so the same networks. Issue 10's (model, span) comparison reads both.
name: fig6_motor_length_strand
W: 32
Q: [0.333333333333333, 0.25, 0.166666666666667, 0.1]
kappa: 1e-3
rho_M: 0.061
f0: {logspace: [1e-3, 1e-1, 7]}
motor: [dipole, restlength]
motor_span: strand
realizations: 2
seed: 1
measure: [linear]
preset: fast
