# aftc vehicle and design configuration for a vehicle with hydraulic actuators: the paper's
# vehicle (Table 1) and design, each actuator a first-order lag of 1/60 s (1/(s/60 + 1), as in
# MathWorks' "Robust Control of Active Suspension"). The observer runs behind the actuator's model
# so that the lag is not read as a fault; the plant takes the same actuator. SI units unless stated.
# Defaults: the paper's Table 1 (Liu, Pang & Shang, Appl. Sci. 2018, 8, 2568).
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

actuator:
  time_constant_s: 0.0166667   # first-order lag tau [s]: F' = (u - F)/tau (0: the ideal actuator)
  force_limit_n: 3000          # |u| <= this [N]: the controller never commands more
  rate_limit_n_per_s: 0        # |du/dt| <= this [N/s] (0: none)

design:
  fault_gain_n: 50.0        # M = 50 I: one fault unit is 50 N (MODEL.md)
  controller:               # Controller I, paper eq. 21-24
    Sz: [6, 3, 20, 20, 0.15, 0.15]   # zs'', phi'', defl_f, defl_r, uf, ur
    Sw: [0.0014, 0.0014, 1, 1]       # zrf, zrr, f~f, f~r
    eps_reg: 1.0e-3         # fictitious sensor noise regularising the singular problem
    gamma_backoff: 1.05     # central controller at 1.05 gamma_opt
    bisection_rel_tol: 1.0e-6
  observer:                 # Theorem 1
    method: riccati         # riccati (central H-inf filter, default) | lmi (DSDP)
    beta: 0.8               # bound on ||T_f~w||_inf
    eps_obs: 2.0e-4         # sensor-noise channel De = [0, eps_obs I] (units of y)
    lmi_gain_weight: 1.0    # lmi only: weight of trace(Z) bounding the gain
