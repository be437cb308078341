# typo in a key
W: 16
kapa: 1e-3
