f0: [0, 0.01]
realizations: {min: 2, max: 4, group: [motor_spam]}
