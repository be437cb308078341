# an adaptive rule needs min and max
W: 16
realizations: {min: 4, target: 0.1, of: G_G0}
