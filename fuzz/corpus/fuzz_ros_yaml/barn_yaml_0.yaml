image: m.pgm
resolution: 0.15
origin: [-4.5, 0.0, 0]
occupied_thresh: 0.50
free_thresh: 0.50
negate: 0