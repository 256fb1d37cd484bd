# Wheelbase preview with a wrong speed: the controller believes 10 % more than the vehicle's
# 20 km/h (class C, rear delayed, 0.49 s between the axles). The preview averages the front road
# over the delay's uncertainty until it has measured the delay from the road, then uses that.
name: preview-speed-error
description: ISO class C at 20 km/h, rear delayed; the controller believes 22 km/h
vehicle: ../config/vehicle-preview.yaml
duration_s: 15
rate_hz: 1000
seed: 11
road: {type: random, speed_kmh: 20, iso_class: C, rear: delayed}
preview: {speed_error: 0.1}
cases:
  - {name: passive, controller: passive}
  - {name: comfort, controller: I, preview: false}
  - {name: preview, controller: I}
