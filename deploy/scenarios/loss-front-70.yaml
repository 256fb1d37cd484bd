# The front actuator keeps 0.70 of its effectiveness from 1 s, on the paper's bump (taken at
# 1.5 s), as loss-of-effectiveness.yaml (0.5).
name: loss-front-70
description: Paper bump at 1.5 s; front actuator at 70% effectiveness from 1 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 19
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 1.5}
fault:
  unit: newton
  events:
    - {t: 1.0, actuator: front, kind: loss, value: 0.70}
