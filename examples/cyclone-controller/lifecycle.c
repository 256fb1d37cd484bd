#include "lifecycle.h"

#include <math.h>
#include <stdio.h>

static int refuse(cyc_lifecycle *l, unsigned run_id) {
  l->refused_run_id = run_id;
  return 0;
}

int cyc_on_run_control(cyc_lifecycle *l, unsigned run_id, unsigned action, unsigned timing, double duration_s,
                       double rate_hz) {
  if (action == CYC_STOP) return 0;
  if (action > CYC_START) {
    snprintf(l->refusal, sizeof l->refusal, "unknown action %u", action);
    return refuse(l, run_id);
  }
  if (timing > 1) {
    snprintf(l->refusal, sizeof l->refusal, "unknown timing %u", timing);
    return refuse(l, run_id);
  }
  if (!isfinite(duration_s) || duration_s > 3600.0) {
    snprintf(l->refusal, sizeof l->refusal, "duration_s %g is not finite or above 3600 s", duration_s);
    return refuse(l, run_id);
  }
  if (!isfinite(rate_hz) || fabs(rate_hz - l->rate_hz) > 1e-6 * l->rate_hz) {
    snprintf(l->refusal, sizeof l->refusal, "the run needs %g Hz, this component runs at %g Hz (the gains file's sampled.rate_hz)",
             rate_hz, l->rate_hz);
    return refuse(l, run_id);
  }
  l->refused_run_id = 0;
  l->refusal[0] = '\0';
  return !(l->holds && run_id == l->run_id);
}

void cyc_prepared(cyc_lifecycle *l, unsigned run_id, int lockstep, long long now_ns) {
  l->holds = 1;
  l->run_id = run_id;
  l->lockstep = lockstep;
  l->prepared_ns = now_ns;
  l->prepared_once = 1;
}

void cyc_joined(cyc_lifecycle *l, unsigned run_id) {
  l->holds = 1;
  l->run_id = run_id;
  l->lockstep = 0;
}

int cyc_sample_run(const cyc_lifecycle *l, unsigned run_id, long long now_ns) {
  if (l->holds && run_id == l->run_id) return CYC_SAMPLE_CURRENT;
  const int in_grace = l->prepared_once && now_ns - l->prepared_ns < 1000000000LL;
  return in_grace ? CYC_SAMPLE_STRAGGLER : CYC_SAMPLE_OTHER;
}
