r_b: 0.3
r_b: 1e9
