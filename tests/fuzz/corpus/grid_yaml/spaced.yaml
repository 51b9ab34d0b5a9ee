image: grid.png
resolution:  0.1
origin: [ -3.5 ,2, 0]
