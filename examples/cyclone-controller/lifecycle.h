/* aftc's run lifecycle, as a node driven by samples follows it (no DDS, no clock: times given):
 *   - a Prepare or Start it cannot do (unknown action or timing, duration not finite or above
 *     3600 s, another loop rate) is refused: it carries on, and its health names the run and
 *     the reason until the next accepted Prepare/Start;
 *   - a Prepare or Start of another run than the one held prepares that run (timing as asked);
 *   - a Stop changes nothing here (the controller acts only on samples);
 *   - samples of a run not held are joined (realtime), except, for 1 s after a prepare, those
 *     of other runs (stragglers of the run it left), which are dropped. */
#ifndef CYC_LIFECYCLE_H
#define CYC_LIFECYCLE_H

enum { CYC_STOP = 0, CYC_PREPARE = 1, CYC_START = 2 };
enum { CYC_SAMPLE_CURRENT, CYC_SAMPLE_STRAGGLER, CYC_SAMPLE_OTHER };

typedef struct {
  double rate_hz;
  int holds, lockstep, prepared_once;
  unsigned run_id, refused_run_id;
  long long prepared_ns;
  char refusal[256];
} cyc_lifecycle;

/* 1 if the node prepares `run_id` now (it then calls cyc_prepared), 0 if nothing changes
 * (a refusal is recorded). */
int cyc_on_run_control(cyc_lifecycle *l, unsigned run_id, unsigned action, unsigned timing, double duration_s,
                       double rate_hz);
void cyc_prepared(cyc_lifecycle *l, unsigned run_id, int lockstep, long long now_ns);
void cyc_joined(cyc_lifecycle *l, unsigned run_id);
int cyc_sample_run(const cyc_lifecycle *l, unsigned run_id, long long now_ns);

#endif
