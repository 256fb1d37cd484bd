/* The controller as a DDS participant over Eclipse Cyclone DDS: aftc's topics, QoS and rules
 * (docs/interface.md), with the control law of control.h.
 *
 *   in:  <prefix>/sensor (SensorSample), <prefix>/estimate (FaultEstimate),
 *        <prefix>/mode_command (ModeCommand), <prefix>/run_control (RunControl)
 *   out: <prefix>/command (ForceCommand, one per accepted sample, seq = the sample's),
 *        <prefix>/health (ComponentHealth as "controller", 10 Hz) */
#ifndef CYC_NODE_H
#define CYC_NODE_H

#include <signal.h>

#include "control.h"

typedef struct {
  const char *gains_path;
  int domain;
  const char *topic_prefix;
  unsigned vehicle_id;
  cyc_type type;
  cyc_mode mode;
  cyc_diagnosis diagnosis;
  int estimate_stale_samples; /* realtime: an older estimate counts as lost (5) */
  int settle_samples;         /* fresh estimates needed after a loss (500) */
} cyc_options;

/* Runs until *stop is set (SIGINT/SIGTERM). Returns the exit code: 0 clean stop, 1 DDS failure. */
int cyc_run_node(const cyc_options *o, const cyc_gains *g, volatile sig_atomic_t *stop);

#endif
