# Run-time settings of the DDS components (aftc-plant, aftc-observer, aftc-controller), given to
# each with --settings FILE (`launch` passes it on). Every key is optional; the values here are
# the built-in defaults (a unit test keeps them equal). Ranges and meaning:
# common/include/aftc/component_settings.hpp.
plant:
  command_budget_fraction: 0.8   # realtime: part of a period to wait for command k after sample k
  safe_state_periods: 5          # realtime: periods without a command before zero force (safe state)
  max_lag_periods: 20            # realtime: a plant further behind its schedule re-anchors it
observer:
  max_bridged_samples: 10        # lost samples bridged by prediction; more restart the estimate
controller:
  estimate_stale_samples: 4      # realtime: an older estimate counts as lost (Controller I only)
  settle_samples: 500            # fresh estimates needed after a restarted observer compensates (a late one whose estimates come back unbroken: none)
