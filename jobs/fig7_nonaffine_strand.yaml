# fig7_nonaffine_strand.yaml - jobs/fig7_nonaffine.yaml with motor_span: strand
# (docs/MODEL.md "Motor span": a motor joins two consecutive crosslinks of a filament, m >= 1
# segments apart), as its own campaign so that the segment figures stay as they are; the
# same seeds, so the same networks. Issue 10's (model, span) comparison reads both.
name: fig7_nonaffine_strand
W: 32
Q: 0.25
kappa: 1e-3
rho_M: [0, 0.061]
f0: [0, 0.01]
zip: [[rho_M, f0]]
motor: [dipole, restlength]
motor_span: strand
realizations: 4
seed: 1
measure: [linear, nonaffine]
preset: fast
