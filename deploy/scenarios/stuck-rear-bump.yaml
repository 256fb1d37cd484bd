# The rear actuator sticks in the middle of the paper's bump (taken at 1 s), where its force is
# large, and is freed at 6 s.
name: stuck-rear-bump
description: Paper bump at 1 s; rear actuator stuck at 1.2 s (mid-bump, large force) until 6 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 29
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 1.0}
fault:
  unit: newton
  events:
    - {t: 1.2, actuator: rear, kind: stuck}
    - {t: 6.0, actuator: rear, kind: clear}
