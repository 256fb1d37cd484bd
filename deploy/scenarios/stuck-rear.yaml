# The rear actuator sticks at 2 s (holds the force it had) on the paper's random road. The
# equivalent additive fault (stuck force - command) is estimated; compensating it through the
# stuck actuator winds the command up (isolation enabled: false shows it). With the isolation,
# Controller II finds the actuator stuck, stops compensating it and returns after the release.
name: stuck-rear
description: Class C at 20 km/h; rear actuator stuck from 2 s to 8 s
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
seed: 17
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events:
    - {t: 2.0, actuator: rear, kind: stuck}
    - {t: 8.0, actuator: rear, kind: clear}
