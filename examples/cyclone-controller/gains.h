/* The sampled controller of an aftc gains file (JSON, written by aftc-design --out gains.json):
 * Controller I as the aftc cores run it at the loop rate, and the fault gain M.
 *
 *   xc_{k+1} = Ad xc_k + Bd y_k,   uN_k = Cd xc_k + Dd y_k   [N]
 *   uC_k = -w M f_hat_k                                      [N], f_hat in fault units
 */
#ifndef CYC_GAINS_H
#define CYC_GAINS_H

#include <stddef.h>

/* Controller I may have any order up to CYC_MAX_ORDER (aftc's own designs: 12; a user's own
 * controller, aftc-design --controller-file: any, 0 for a static u = Dd y). */
enum { CYC_MAX_ORDER = 64, CYC_NY = 4, CYC_NU = 2 };

typedef struct {
  double rate_hz; /* sampled.rate_hz: the only loop rate these matrices are for */
  int order;      /* n: the rows of sampled.controller.Ad */
  double Ad[CYC_MAX_ORDER][CYC_MAX_ORDER], Bd[CYC_MAX_ORDER][CYC_NY], Cd[CYC_NU][CYC_MAX_ORDER], Dd[CYC_NU][CYC_NY];
  double M[CYC_NU][CYC_NU]; /* observer.M [N per fault unit] */
} cyc_gains;

/* Reads `path`. Returns 0, or -1 with `err` holding "FILE: field 'F' = V: reason". */
int cyc_load_gains(const char *path, cyc_gains *g, char *err, size_t err_len);

#endif
