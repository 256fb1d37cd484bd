# A user's own Controller I for the tests: skyhook damping, u = -c v at each body corner
# (c = 1500 N s/m, a = 1.2 m, b = 1.5 m): uf = -c (zs' - a phi'), ur = -c (zs' + b phi').
# A static output feedback (order 0), stable with the paper's vehicle.
time: continuous
Ac: []
Bc: []
Cc: []
Dc:
  - [-1500, 1800, 0, 0]
  - [-1500, -2250, 0, 0]
