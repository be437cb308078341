motor_span: {linspace: [0, 1, 2]}
