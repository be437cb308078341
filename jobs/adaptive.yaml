# adaptive.yaml - adaptive sampling (docs/ADAPTIVE.md): realizations go where the noise is.
# Three points of jobs/quick.yaml: passive (f0 = 0: G/G0 is exactly 1), below the dipole
# threshold (0.004: G/G0 = 0.98 +- 0.002) and above it (0.02: G/G0 from 1.3 to 26 in 24
# realizations, one of them unstable). Every point starts with 2 realizations and gets 2 more
# while the relative standard error of the mean of G/G0 is above 0.2, up to 12: the first two
# stop at 2, the third at 8 (12 realizations in all instead of 36; 1.8 CPU seconds, `time
# ./build/motornet run jobs/adaptive.yaml --db /tmp/a.db --threads 1`). tests/check_adaptive.sh
# runs it.
name: adaptive
W: 16
Q: 0.25
kappa: 1e-3
rho_M: 0.061
f0: [0, 0.004, 0.02]
motor: dipole
motor_span: segment   # named: a job with motors that names none spans strands
realizations: {min: 2, max: 12, target: 0.2, of: G_G0}
seed: 1
measure: [linear]
preset: fast
