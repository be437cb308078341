W: 16
motor_span: [segment, rope]
