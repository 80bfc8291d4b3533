timing: {T_s: 0.05, duration_s: 1e308}
seed: 18446744073709551615
