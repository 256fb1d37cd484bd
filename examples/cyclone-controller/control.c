#include "control.h"

#include <math.h>
#include <string.h>

void cyc_diagnosis_defaults(cyc_diagnosis *d) {
  d->use_residual = 0;
  d->on_threshold = 0.25;
  d->off_threshold = 0.1;
  d->confirm_samples = 5;
  d->release_s = 0.5;
  d->fade_s = 0.0;
}

const char *cyc_diagnosis_problem(const cyc_diagnosis *d) {
  if (!(d->on_threshold > 0) || !isfinite(d->on_threshold)) return "on_threshold must be > 0";
  if (!(d->off_threshold >= 0) || !(d->off_threshold < d->on_threshold)) {
    return "off_threshold must be >= 0 and below on_threshold";
  }
  if (d->confirm_samples < 1 || d->confirm_samples > 100000) return "confirm_samples must be in 1..100000";
  if (!(d->release_s >= 0) || !isfinite(d->release_s)) return "release_s must be >= 0";
  if (!(d->fade_s >= 0) || !(d->fade_s <= 10)) return "fade_s must be in [0, 10] s";
  return NULL;
}

void cyc_controller_init(cyc_controller *c, const cyc_gains *g, const cyc_diagnosis *d, cyc_type t, cyc_mode m) {
  memset(c, 0, sizeof *c);
  c->g = g;
  c->diag = *d;
  const long release = lround(d->release_s * g->rate_hz);
  c->release_samples = release > 1 ? (int)release : 1;
  c->fade_per_step = d->fade_s > 0 ? 1.0 / (d->fade_s * g->rate_hz) : 1.0;
  c->type = t;
  c->mode = m;
}

void cyc_controller_reset(cyc_controller *c) {
  memset(c->xc, 0, sizeof c->xc);
  c->above = c->below = c->detected = 0;
  c->weight = 0.0;
  c->requested = 0;
}

/* Threshold with hysteresis; returns the detection state. */
static int diagnose(cyc_controller *c, double magnitude) {
  if (!c->detected) {
    c->above = magnitude > c->diag.on_threshold ? c->above + 1 : 0;
    if (c->above >= c->diag.confirm_samples) {
      c->detected = 1;
      c->below = 0;
    }
  } else {
    c->below = magnitude < c->diag.off_threshold ? c->below + 1 : 0;
    if (c->below >= c->release_samples) {
      c->detected = 0;
      c->above = 0;
    }
  }
  return c->detected;
}

/* The compensation weight of this sample. */
static double switch_weight(cyc_controller *c, double magnitude, int valid) {
  const int detected = diagnose(c, valid ? magnitude : 0.0);
  c->requested = c->type == CYC_II && valid && (c->mode == CYC_ON || (c->mode == CYC_AUTO && detected));
  c->weight = c->requested ? fmin(1.0, c->weight + c->fade_per_step) : fmax(0.0, c->weight - c->fade_per_step);
  if (!valid) c->weight = 0.0; /* never compensate with an unusable estimate */
  return c->weight;
}

int cyc_controller_step(cyc_controller *c, const cyc_input *in, cyc_output *out) {
  const cyc_gains *g = c->g;
  for (int i = 0; i < CYC_NY; ++i) {
    if (!isfinite(in->y[i])) return -1;
  }
  if (in->estimate_valid && (!isfinite(in->f_hat[0]) || !isfinite(in->f_hat[1]) || !isfinite(in->residual_norm))) {
    return -1;
  }
  const int n = g->order;
  double uN[CYC_NU], next[CYC_MAX_ORDER];
  for (int i = 0; i < CYC_NU; ++i) {
    double s = 0;
    for (int k = 0; k < n; ++k) s += g->Cd[i][k] * c->xc[k];
    for (int k = 0; k < CYC_NY; ++k) s += g->Dd[i][k] * in->y[k];
    uN[i] = s;
  }
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int k = 0; k < n; ++k) s += g->Ad[i][k] * c->xc[k];
    for (int k = 0; k < CYC_NY; ++k) s += g->Bd[i][k] * in->y[k];
    next[i] = s;
  }
  memcpy(c->xc, next, (size_t)n * sizeof next[0]);

  const double magnitude = !in->estimate_valid ? 0.0
                           : c->diag.use_residual ? in->residual_norm
                                                  : fmax(fabs(in->f_hat[0]), fabs(in->f_hat[1]));
  const double w = switch_weight(c, magnitude, in->estimate_valid);
  for (int i = 0; i < CYC_NU; ++i) {
    const double mf = g->M[i][0] * in->f_hat[0] + g->M[i][1] * in->f_hat[1];
    out->uC[i] = w > 0 ? -w * mf : 0.0;
    out->uN[i] = c->type == CYC_PASSIVE ? 0.0 : uN[i];
    out->u[i] = out->uN[i] + out->uC[i];
  }
  out->compensation_on = c->requested;
  out->weight = w;
  out->fault_detected = c->detected;
  return 0;
}

const char *cyc_measurement_problem(const double y[CYC_NY]) {
  for (int i = 0; i < CYC_NY; ++i) {
    if (!isfinite(y[i])) return "not a finite number";
  }
  if (fabs(y[0]) > 20.0) return "heave velocity beyond 20 m/s";
  if (fabs(y[1]) > 10.0) return "pitch rate beyond 10 rad/s";
  if (fabs(y[2]) > 0.3 || fabs(y[3]) > 0.3) return "deflection beyond the physical travel";
  return NULL;
}

void cyc_gate_reset(cyc_gate *g) {
  g->lost = 0;
  g->fresh_streak = 0;
}

int cyc_gate_update(cyc_gate *g, unsigned long long k, int have_estimate, unsigned long long estimate_seq, int *fresh,
                    int *valid) {
  int change = CYC_GATE_NONE;
  *fresh = *valid = 0;
  if (have_estimate && estimate_seq + g->stale >= k) {
    *fresh = 1;
    if (g->lost && ++g->fresh_streak >= g->settle) {
      g->lost = 0;
      change = CYC_GATE_SETTLED;
    }
    *valid = !g->lost;
    return change;
  }
  g->fresh_streak = 0;
  if (!g->lost && k > g->stale) {
    g->lost = 1;
    change = CYC_GATE_LOST;
  }
  return change;
}
