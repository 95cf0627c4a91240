r_safe_m: [600, 300]
