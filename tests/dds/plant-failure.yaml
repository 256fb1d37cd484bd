# A plant whose integration fails: CVODE limited to 10 internal steps per sample, enough on the
# flat road, too few where the bump starts (t = 0.5 s): CV_TOO_MUCH_WORK (-1), deterministically.
name: plant-failure
vehicle: ../../deploy/config/vehicle.yaml
duration_s: 1.5
rate_hz: 1000
time_mode: sampled
road: {type: bump, speed_kmh: 45, height_m: 0.1, length_m: 5, start_s: 0.5, rear: delayed}
plant: {max_steps: 10}
cases:
  - {name: I_nofault, controller: I}
  - {name: II_nofault, controller: II}
