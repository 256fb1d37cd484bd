# Wheelbase preview and a stuck front actuator: ISO class C at 72 km/h, rear delayed, the front
# actuator stuck from 5 s. Controller II isolates it and takes over with the rear alone; the
# preview is withheld while an actuator is stuck (it shows as "stuck" in the recording).
name: preview-stuck-front
description: ISO class C at 72 km/h, rear delayed; front actuator stuck from 5 s; preview withheld
vehicle: ../config/vehicle-preview.yaml
duration_s: 15
rate_hz: 1000
seed: 5
road: {type: random, speed_kmh: 72, iso_class: C, rear: delayed}
fault:
  unit: newton
  events:
    - {t: 5.0, actuator: front, kind: stuck, value: 0}
isolation: {enabled: true}
cases:
  - {name: comfort_fault, controller: II, fault: true, preview: false}
  - {name: preview_fault, controller: II, fault: true}
