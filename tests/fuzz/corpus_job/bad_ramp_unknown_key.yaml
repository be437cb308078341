ramp:
  min: 0.01
  stesp: 10
