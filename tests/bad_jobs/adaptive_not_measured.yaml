# Gamma is measured only with measure nonaffine
W: 16
measure: linear
realizations: {min: 4, max: 32, target: 0.1, of: Gamma}
