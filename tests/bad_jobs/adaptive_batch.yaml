# a batch of 0 realizations would never grow
W: 16
realizations: {min: 4, max: 32, target: 0.1, of: G_G0, batch: 0}
