measure: [ramp]
ramp: {min: 0.5, max: 0.1, steps: 10}
