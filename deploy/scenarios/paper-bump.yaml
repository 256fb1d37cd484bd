# The paper's bump-road study (section 4.2, Figures 7-9, Table 2).
name: paper-bump
description: 100 mm x 5 m bump at 45 km/h, same input front and rear; ramp fault 0 -> 13.5 -> 0 units on both actuators
vehicle: ../config/vehicle.yaml
duration_s: 10
rate_hz: 1000
time_mode: sampled
seed: 1
road:
  type: bump
  speed_kmh: 45
  height_m: 0.1
  length_m: 5
  start_s: 0
  rear: identical
fault:
  unit: paper          # one unit = design.fault_gain_n newtons (M = 50 I)
  events:
    - {t: 0.3, actuator: both, kind: ramp, value: 5}    # slope +5 units/s
    - {t: 3.0, actuator: both, kind: ramp, value: -5}   # slope -5 units/s
    - {t: 5.7, actuator: both, kind: offset, value: 0}  # back to zero: end of the triangle
diagnosis:
  signal: f_hat
  on_threshold: 0.25   # fault units (12.5 N): 6x the largest fault-free |f_hat| seen (README)
  off_threshold: 0.1
  confirm_samples: 5
  release_s: 0.5
  fade_s: 0            # compensation steps in (bumpless fade off)
# Paper Table 2 (RMS, bump road) and the fault RMS of section 4.2, shown beside ours.
paper_reference:
  I_nofault.zs_ddot: 0.8770
  I_nofault.phi_ddot: 0.4141
  I_nofault.defl_f: 0.0196
  I_nofault.defl_r: 0.0190
  I_nofault.tire_load_f: 411.8726
  I_nofault.tire_load_r: 439.6549
  I_fault.zs_ddot: 1.5053
  I_fault.phi_ddot: 0.4290
  I_fault.defl_f: 0.0277
  I_fault.defl_r: 0.0276
  I_fault.tire_load_f: 470.1569
  I_fault.tire_load_r: 486.6650
  II_fault.zs_ddot: 0.8772
  II_fault.phi_ddot: 0.4145
  II_fault.defl_f: 0.0196
  II_fault.defl_r: 0.0191
  II_fault.tire_load_f: 413.0139
  II_fault.tire_load_r: 439.0177
  fault_rms_true: 5.7276
  fault_rms_estimate: 5.7829
