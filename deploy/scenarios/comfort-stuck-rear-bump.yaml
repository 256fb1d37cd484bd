# The comfort controller (vehicle-comfort.yaml) with the rear actuator stuck in the middle of the
# paper's bump, where its force is large, freed at 6 s. Without anti-windup Controller I's rear
# command would climb far beyond the actuator's limit while the actuator holds its force, and the
# release would apply it at once; with the conditioning its command follows the stuck force.
name: comfort-stuck-rear-bump
description: Comfort gains; paper bump at 1 s; rear actuator stuck at 1.2 s (mid-bump) until 6 s
vehicle: ../config/vehicle-comfort.yaml
duration_s: 10
rate_hz: 1000
seed: 29
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 1.0}
fault:
  unit: newton
  events:
    - {t: 1.2, actuator: rear, kind: stuck}
    - {t: 6.0, actuator: rear, kind: clear}
