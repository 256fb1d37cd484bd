# The paper's random-road study (section 4.1, Figures 4-6).
name: paper-random
description: ISO 8608 class C random road (Gq(n0) = 256e-6 m^3) at 20 km/h, same input front and rear; ramp fault 0 -> 4 -> 0 units
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
time_mode: sampled
seed: 1
road:
  type: random
  speed_kmh: 20
  iso_class: C
  cutoff_per_m: 0.011
  rear: identical
fault:
  unit: paper
  events:
    - {t: 1.0, actuator: both, kind: ramp, value: 2}
    - {t: 3.0, actuator: both, kind: ramp, value: -2}
    - {t: 5.0, actuator: both, kind: offset, value: 0}
diagnosis:
  signal: f_hat
  on_threshold: 0.25
  off_threshold: 0.1
  confirm_samples: 5
  release_s: 0.5
  fade_s: 0            # compensation steps in (bumpless fade off)
paper_reference:
  fault_rms_true: 1.4535
  fault_rms_estimate: 1.4756
