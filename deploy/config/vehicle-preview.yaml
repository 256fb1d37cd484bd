# aftc vehicle and design configuration for the comfort controller with wheelbase preview (beyond
# the paper; README "Wheelbase preview"): vehicle-comfort.yaml with design.preview enabled. The rear
# wheel meets the front wheel's road (a + b)/v later; the front road is estimated from y and fed
# forward to the rear. SI units unless stated.
vehicle:
  ms: 600.0       # sprung mass [kg]
  muf: 36.0       # front unsprung mass [kg]
  mur: 36.0       # rear unsprung mass [kg]
  Iy: 3000.0      # pitch moment of inertia [kg m^2]
  kf: 16000.0     # front suspension stiffness [N/m]
  kr: 16000.0     # rear suspension stiffness [N/m]
  ktf: 160000.0   # front tyre stiffness [N/m]
  ktr: 160000.0   # rear tyre stiffness [N/m]
  cf: 980.0       # front damping [N s/m]
  cr: 1200.0      # rear damping [N s/m]
  a: 1.2          # CG to front axle [m]
  b: 1.5          # CG to rear axle [m]

actuator:                   # the paper's ideal actuator (vehicle-hydraulic.yaml: a lagged one)
  time_constant_s: 0        # first-order lag tau [s]: F' = (u - F)/tau (0: ideal)
  force_limit_n: 3000       # |u| <= this [N]: the controller never commands more
  rate_limit_n_per_s: 0     # |du/dt| <= this [N/s] (0: none)

design:
  fault_gain_n: 50.0        # M = 50 I: one fault unit is 50 N (MODEL.md)
  controller:
    method: iso_h2          # paper_hinf (vehicle.yaml) | iso_h2 (this file) | iso_hinf
    iso:                    # the ISO-weighted problem (methods iso_h2, iso_hinf)
      comfort_ref_m_s2: 0.315        # Wk-weighted zs'' reference (ISO 2631-1 Annex C)
      pitch_arm_m: 0.4               # pitch enters as 0.4 m/rad x phi'' (ISO 2631-1 factor for pitch)
      force_ref_n: 1000              # actuator force reference
      deflection_ref_m: [0.0267, 0.0267]  # starting references; adjusted by the variance bounds
      tyre_load_ref_n: [1200, 1000]
      variance_constraints: true     # min comfort s.t. the two bounds below (Skelton's iteration)
      max_deflection_vs_passive: 1.0 # deflection RMS <= passive
      max_tyre_load_vs_passive: 1.08 # tyre load RMS <= 1.08 passive (the limit 1.10 less 2% margin)
      constraint_speeds_m_s: [5.5556, 20.0]  # bounds also hold with the rear delayed at 20 and 72 km/h
      load_corner_hz: 0.1            # slow actuator-force loads (payload, offset faults) in the design:
      load_rms_n: 100                #   0.1 Hz low pass, 100 N RMS; they keep the static stiffness
      rattle_space_m: 0.08           # +- stroke; peaks are reported against it
      road_gq_m3: 256.0e-6           # design road: ISO 8608 class C slope (zr' white)
      road_speed_m_s: 20.0
      sensor_noise_density: [1.0e-3, 2.0e-4, 5.0e-5, 5.0e-5]  # y noise per sqrt(Hz): zs', phi', defl_f, defl_r
    # The paper's weighted H-infinity problem (method paper_hinf), kept for comparison:
    Sz: [6, 3, 20, 20, 0.15, 0.15]   # zs'', phi'', defl_f, defl_r, uf, ur
    Sw: [0.0014, 0.0014, 1, 1]       # zrf, zrr, f~f, f~r
    eps_reg: 1.0e-3         # fictitious sensor noise regularising the singular problem
    gamma_backoff: 1.05     # central controller at 1.05 gamma_opt
    bisection_rel_tol: 1.0e-6
  preview:                  # wheelbase preview (needs method iso_h2)
    enabled: true
    road_corner_hz: 0.2     # each wheel's road height in the estimator: the design road, low pass here [Hz]
    horizon_s: 0.6          # the longest preview used [s] (the kernel is cut there)
  observer:                 # Theorem 1
    method: riccati         # riccati (central H-inf filter, default) | lmi (DSDP)
    beta: 0.8               # bound on ||T_f~w||_inf
    eps_obs: 2.0e-4         # sensor-noise channel De = [0, eps_obs I] (units of y)
    lmi_gain_weight: 1.0    # lmi only: weight of trace(Z) bounding the gain
