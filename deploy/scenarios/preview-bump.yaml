# Wheelbase preview on the paper's bump (100 mm x 5 m at 45 km/h) with the rear wheel meeting it
# (a + b)/v = 0.216 s after the front, as on a real car.
name: preview-bump
description: 100 mm x 5 m bump at 45 km/h, rear delayed; comfort controller with and without wheelbase preview
vehicle: ../config/vehicle-preview.yaml
duration_s: 6
rate_hz: 1000
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 1.0, rear: delayed}
cases:
  - {name: passive, controller: passive}
  - {name: comfort, controller: I, preview: false}
  - {name: preview, controller: I}
