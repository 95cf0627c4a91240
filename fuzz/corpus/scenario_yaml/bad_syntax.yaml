name: x
duration_s: [1, 2
