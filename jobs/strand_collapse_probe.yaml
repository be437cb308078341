# strand_collapse_probe.yaml - the collapse question of issue 10 at small cost: dipole motors
# on segments and on strands of the same W = 32 networks, every rho_M and f0 of
# fig4_motor_density, 2 realizations (docs/REPRODUCTION.md, "Motor span": 446 CPU s, 774 s
# wall on 2 threads of a loaded machine).
name: strand_collapse_probe
W: 32
Q: 0.25
kappa: 1e-3
rho_M: [0.01, 0.03, 0.061, 0.12]
f0: {logspace: [1e-3, 1e-1, 7]}
motor: dipole
motor_span: [segment, strand]
realizations: 2
seed: 1
measure: [linear]
preset: fast
