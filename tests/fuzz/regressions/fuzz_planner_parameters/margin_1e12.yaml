footprint_margin: 1e12
