# a typo in a key of the rule
W: 16
realizations: {min: 4, max: 32, targte: 0.1, of: G_G0}
