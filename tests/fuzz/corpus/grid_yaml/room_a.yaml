image: grid.png
resolution: 0.05
origin: [-4.05, -1.95, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
