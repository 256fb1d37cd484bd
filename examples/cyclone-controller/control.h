/* aftc's controller rules in plain C (no DDS, no clock), the same as aftc-controller's:
 *
 *   Controller I:   uN_k = Cd xc_k + Dd y_k,  xc_{k+1} = Ad xc_k + Bd y_k            [N]
 *   Controller II:  uC_k = -w M f_hat_k; w ramps 0 -> 1 over fade_s (1 at once if 0)  [N]
 *   passive:        uN = 0 (the state still advances), uC = 0
 *   diagnosis (compensation auto): on when max|f_hat| (or the residual norm) > on_threshold for
 *   confirm_samples samples in a row, off after release_s below off_threshold
 *   compensation acts only with Controller II and a usable estimate (mode on, or auto and
 *   detected); without a usable estimate w = 0 at once
 *
 * Inputs: a sample is rejected (no command) if not finite or physically impossible
 * (|zs'| > 20 m/s, |phi'| > 10 rad/s, |deflection| > 0.3 m). */
#ifndef CYC_CONTROL_H
#define CYC_CONTROL_H

#include "gains.h"

typedef enum { CYC_PASSIVE = 0, CYC_I = 1, CYC_II = 2 } cyc_type;
typedef enum { CYC_AUTO = 0, CYC_ON = 1, CYC_OFF = 2 } cyc_mode;

typedef struct {
  int use_residual;        /* 0: max|f_hat| [fault units], 1: the estimate's residual_norm */
  double on_threshold;     /* 0.25 */
  double off_threshold;    /* 0.1 */
  int confirm_samples;     /* 5 */
  double release_s;        /* 0.5 */
  double fade_s;           /* 0 */
} cyc_diagnosis;

typedef struct {
  double y[CYC_NY];       /* zs' [m/s], phi' [rad/s], defl_f [m], defl_r [m] */
  double f_hat[CYC_NU];   /* [fault units] */
  double residual_norm;
  int estimate_valid;     /* 0: no usable estimate (Controller I only) */
} cyc_input;

typedef struct {
  double u[CYC_NU], uN[CYC_NU], uC[CYC_NU]; /* [N] */
  int compensation_on;                      /* requested (w may still be fading) */
  int fault_detected;
  double weight;                            /* w in [0, 1] */
} cyc_output;

typedef struct {
  const cyc_gains *g;
  cyc_diagnosis diag;
  int release_samples;
  double fade_per_step;
  double xc[CYC_MAX_ORDER];
  int above, below, detected, requested;
  double weight;
  cyc_type type;
  cyc_mode mode;
} cyc_controller;

void cyc_diagnosis_defaults(cyc_diagnosis *d);
/* NULL if acceptable, else the rule broken (aftc's rules for a scenario's diagnosis). */
const char *cyc_diagnosis_problem(const cyc_diagnosis *d);

void cyc_controller_init(cyc_controller *c, const cyc_gains *g, const cyc_diagnosis *d, cyc_type t, cyc_mode m);
/* A new run: the controller state and the diagnosis from zero. */
void cyc_controller_reset(cyc_controller *c);
/* u_k for sample k, advancing the state. -1 (nothing changed) if an input is not finite. */
int cyc_controller_step(cyc_controller *c, const cyc_input *in, cyc_output *out);

/* NULL if the measurement is acceptable, else why not. */
const char *cyc_measurement_problem(const double y[CYC_NY]);

/* Realtime: the newest estimate is fresh while at most `stale` samples older than the sample
 * answered; without one (after the first `stale` samples of a run) the observer is lost, and
 * compensation waits for `settle` fresh estimates in a row. */
typedef struct {
  unsigned long long stale, settle, fresh_streak;
  int lost;
} cyc_gate;
enum { CYC_GATE_NONE = 0, CYC_GATE_LOST = 1, CYC_GATE_SETTLED = 2 };
void cyc_gate_reset(cyc_gate *g);
/* Sets *fresh and *valid for sample k; returns the change (CYC_GATE_*). */
int cyc_gate_update(cyc_gate *g, unsigned long long k, int have_estimate, unsigned long long estimate_seq, int *fresh,
                    int *valid);

#endif
