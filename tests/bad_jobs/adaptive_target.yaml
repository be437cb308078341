# the target relative standard error must be > 0
W: 16
realizations:
  min: 4
  max: 32
  target: 0
  of: G_G0
