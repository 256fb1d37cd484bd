#include "node.h"

#include <math.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "aftc.h"
#include "endpoints.h"
#include "lifecycle.h"

enum { QUEUE = 256, ESTIMATES = 512, LATENCIES = 8192, TAKE_MAX = 64 };

typedef struct {
  const cyc_options *o;
  cyc_endpoints dds;
  cyc_controller ctl;
  cyc_gate gate;
  cyc_lifecycle life;
  aftc_msgs_SensorSample queue[QUEUE]; /* samples not answered yet, oldest at head */
  int head, len;
  aftc_msgs_FaultEstimate estimates[ESTIMATES]; /* of the run held, at seq % ESTIMATES */
  int have_latest;
  aftc_msgs_FaultEstimate latest;
  int processed_in_run;
  unsigned long long last_seq, rejected, stale, processed, rate_events;
  long long last_sample_ns, rate_start_ns, last_health_ns;
  aftc_msgs_ForceCommand cmd;
  cyc_output last_out;
  double latency_us[LATENCIES], scratch[LATENCIES], latency_max_us;
  int latency_n, latency_next, plant_silent;
  aftc_msgs_ComponentHealth health;
} node;

static const char *const kTypeNames[] = {"passive", "I", "II"}, *const kModeNames[] = {"auto", "on", "off"};

static long long monotonic_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void say(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "aftc-cyclone-controller: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n");
  va_end(ap);
}

static void reset_for_run(node *n, unsigned run_id) {
  cyc_controller_reset(&n->ctl);
  n->last_sample_ns = 0;
  for (int i = 0; i < ESTIMATES; ++i) n->estimates[i].seq = UINT64_MAX; /* none of this run yet */
  n->have_latest = 0;
  while (n->len > 0 && n->queue[n->head].run_id != run_id) n->head = (n->head + 1) % QUEUE, --n->len;
  cyc_gate_reset(&n->gate);
  n->processed_in_run = 0;
  n->last_seq = 0;
  n->latency_n = n->latency_next = 0;
  n->latency_max_us = 0;
}

static void reject(node *n, unsigned long long seq, const char *reason) {
  ++n->rejected;
  if (n->rejected == 1 || n->rejected % 1000 == 0) say("sample %llu rejected: %s (%llu rejected so far)", seq, reason, n->rejected);
}

/* The estimate for sample seq of the run held, or NULL. */
static const aftc_msgs_FaultEstimate *estimate_for(const node *n, unsigned long long seq) {
  const aftc_msgs_FaultEstimate *e = &n->estimates[seq % ESTIMATES];
  return e->run_id == n->life.run_id && e->seq == seq ? e : NULL;
}

static void set_estimate(cyc_input *in, const aftc_msgs_FaultEstimate *e) {
  in->f_hat[0] = e->f_hat[0];
  in->f_hat[1] = e->f_hat[1];
  in->residual_norm = e->residual_norm;
}

/* The estimate for sample k into `in`; returns the sample index of the estimate used. */
static unsigned long long choose_estimate(node *n, unsigned long long k, cyc_input *in) {
  in->estimate_valid = 1;
  if (k == 0) return 0; /* the observer starts from zero: f_hat_0 = 0 exactly */
  if (n->life.lockstep) {
    set_estimate(in, estimate_for(n, k));
    return k;
  }
  const unsigned long long estimate_seq = n->have_latest ? n->latest.seq : 0;
  int fresh, valid;
  const int change = cyc_gate_update(&n->gate, k, n->have_latest, estimate_seq, &fresh, &valid);
  if (fresh) set_estimate(in, &n->latest);
  else ++n->stale;
  in->estimate_valid = valid;
  if (change == CYC_GATE_SETTLED) say("observer estimates settled (%llu fresh samples): compensation allowed again", n->gate.fresh_streak);
  if (change == CYC_GATE_LOST) say("no fresh fault estimate at sample %llu: observer lost, Controller I only", k);
  return estimate_seq;
}

static void record_latency(node *n, double us) {
  n->latency_us[n->latency_next] = us;
  n->latency_next = (n->latency_next + 1) % LATENCIES;
  if (n->latency_n < LATENCIES) ++n->latency_n;
  if (us > n->latency_max_us) n->latency_max_us = us;
}

static void answer(node *n, const aftc_msgs_SensorSample *s) {
  const unsigned long long k = s->seq;
  cyc_input in = {{0}, {0, 0}, 0, 1};
  memcpy(in.y, s->y, sizeof in.y);
  const unsigned long long estimate_seq = choose_estimate(n, k, &in);
  cyc_output out;
  if (cyc_controller_step(&n->ctl, &in, &out) != 0) {
    ++n->rejected;
    say("sample %llu rejected (non-finite value); no command sent", k);
    return;
  }
  n->last_out = out;
  aftc_msgs_ForceCommand *c = &n->cmd;
  c->vehicle_id = n->o->vehicle_id;
  c->run_id = s->run_id;
  c->seq = k;
  c->t_s = s->t_s;
  c->sample_stamp_ns = s->stamp_ns;
  for (int i = 0; i < 2; ++i) {
    c->u[i] = out.u[i];
    c->uN[i] = out.uN[i];
    c->uC[i] = out.uC[i];
    c->f_hat_used[i] = in.f_hat[i];
  }
  c->compensation_weight = out.weight;
  c->compensation_on = out.compensation_on;
  c->fault_detected = out.fault_detected;
  c->estimate_valid = in.estimate_valid;
  c->estimate_seq = estimate_seq;
  c->controller_type = (uint8_t)n->ctl.type;
  c->compensation_mode = (uint8_t)n->ctl.mode;
  c->stamp_ns = monotonic_ns();
  dds_write(n->dds.command, c);
  record_latency(n, (c->stamp_ns - s->stamp_ns) * 1e-3);
  n->last_seq = k;
  n->processed_in_run = 1;
  n->last_sample_ns = monotonic_ns();
  ++n->processed;
  ++n->rate_events;
}

/* Answers the queued samples in order; in lockstep sample k > 0 waits for estimate k. */
static void drain(node *n) {
  while (n->len > 0) {
    const aftc_msgs_SensorSample s = n->queue[n->head];
    const int run = cyc_sample_run(&n->life, s.run_id, monotonic_ns());
    if (run == CYC_SAMPLE_STRAGGLER) {
      n->head = (n->head + 1) % QUEUE, --n->len;
      continue;
    }
    if (run == CYC_SAMPLE_OTHER) {
      cyc_joined(&n->life, s.run_id);
      reset_for_run(n, s.run_id);
      say("joined run %u at sample %llu (realtime)", s.run_id, (unsigned long long)s.seq);
    }
    if (n->processed_in_run && s.seq <= n->last_seq) {
      n->head = (n->head + 1) % QUEUE, --n->len;
      reject(n, s.seq, "duplicated or out-of-order sequence number");
      continue;
    }
    const char *problem = cyc_measurement_problem(s.y);
    if (problem) {
      n->head = (n->head + 1) % QUEUE, --n->len;
      reject(n, s.seq, problem);
      continue;
    }
    if (n->life.lockstep && s.seq > 0 && !estimate_for(n, s.seq)) return; /* wait for f_hat_k */
    n->head = (n->head + 1) % QUEUE, --n->len;
    answer(n, &s);
  }
}

static void on_run_control(node *n, const aftc_msgs_RunControl *c) {
  if (!cyc_on_run_control(&n->life, c->run_id, c->action, c->timing, c->duration_s, c->rate_hz)) {
    if (n->life.refused_run_id == c->run_id && c->action != CYC_STOP) say("run %u refused: %s", c->run_id, n->life.refusal);
    return;
  }
  if (c->controller_type <= CYC_II) n->ctl.type = (cyc_type)c->controller_type;
  if (c->compensation_mode <= CYC_OFF) n->ctl.mode = (cyc_mode)c->compensation_mode;
  cyc_prepared(&n->life, c->run_id, c->timing == 1, monotonic_ns());
  reset_for_run(n, c->run_id);
  say("run %u '%s' prepared (%s): controller %s, compensation %s", c->run_id, c->case_name,
      n->life.lockstep ? "lockstep" : "realtime", kTypeNames[n->ctl.type], kModeNames[n->ctl.mode]);
}

static void on_mode(node *n, const aftc_msgs_ModeCommand *m) {
  if (m->controller_type > CYC_II || m->compensation_mode > CYC_OFF) {
    ++n->rejected;
    say("mode command '%s' rejected: unknown controller/compensation value", m->id);
    return;
  }
  n->ctl.type = (cyc_type)m->controller_type;
  n->ctl.mode = (cyc_mode)m->compensation_mode;
  say("mode '%s': controller %s, compensation %s", m->id, kTypeNames[n->ctl.type], kModeNames[n->ctl.mode]);
}

/* Takes every sample of `reader` and hands those of this vehicle to `handle` (vehicle_id is the
 * first member of every aftc type). */
static void take_all(node *n, dds_entity_t reader, void (*handle)(node *, const void *)) {
  void *samples[TAKE_MAX];
  dds_sample_info_t infos[TAKE_MAX];
  int got;
  do {
    samples[0] = NULL;
    got = dds_take(reader, samples, infos, TAKE_MAX, TAKE_MAX);
    for (int i = 0; i < got; ++i) {
      if (infos[i].valid_data && *(const uint32_t *)samples[i] == n->o->vehicle_id) handle(n, samples[i]);
    }
    if (got > 0) dds_return_loan(reader, samples, got);
  } while (got == TAKE_MAX);
}

static void handle_sample(node *n, const void *p) {
  if (n->len == QUEUE) n->head = (n->head + 1) % QUEUE, --n->len;
  n->queue[(n->head + n->len++) % QUEUE] = *(const aftc_msgs_SensorSample *)p;
}
static void handle_estimate(node *n, const void *p) {
  const aftc_msgs_FaultEstimate *e = p;
  if (e->run_id != n->life.run_id) return;
  n->estimates[e->seq % ESTIMATES] = *e;
  if (!n->have_latest || e->seq >= n->latest.seq) n->latest = *e, n->have_latest = 1;
}
static void handle_mode(node *n, const void *p) { on_mode(n, p); }
static void handle_run(node *n, const void *p) { on_run_control(n, p); }

static int compare_doubles(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double percentile(node *n, double q) {
  if (n->latency_n == 0) return 0;
  return n->scratch[(int)fmin(n->latency_n - 1, floor(q * (n->latency_n - 1) + 0.5))];
}

/* State and detail as aftc-controller reports them. */
static void health_state(node *n, long long now) {
  aftc_msgs_ComponentHealth *h = &n->health;
  const double bound_s = fmax(0.1, 10.0 / n->life.rate_hz);
  const double silent_s = n->last_sample_ns > 0 ? (now - n->last_sample_ns) * 1e-9 : 0.0;
  const int silent = n->life.holds && n->last_sample_ns > 0 && silent_s > bound_s;
  if (silent && !n->plant_silent) say("no samples from the plant for %.3f s (last sample %llu): no commands", silent_s, n->last_seq);
  if (!silent && n->plant_silent) say("samples from the plant are back");
  n->plant_silent = silent;
  if (!n->life.holds) {
    h->state = 1;
    snprintf(h->detail, sizeof h->detail, "waiting for samples");
  } else if (silent) {
    h->state = 3;
    snprintf(h->detail, sizeof h->detail, "no samples from the plant for %.3f s (last sample %llu): no commands", silent_s,
             n->last_seq);
  } else if (n->gate.lost) {
    h->state = 3;
    snprintf(h->detail, sizeof h->detail, "observer lost: Controller I only (run %u)", n->life.run_id);
  } else {
    h->state = 2;
    snprintf(h->detail, sizeof h->detail, "run %u", n->life.run_id);
  }
}

static void publish_health(node *n) {
  const long long now = monotonic_ns();
  aftc_msgs_ComponentHealth *h = &n->health;
  health_state(n, now);
  h->unmatched_readers = cyc_unmatched_readers(&n->dds);
  h->run_id = n->life.run_id;
  h->refused_run_id = n->life.refused_run_id;
  snprintf(h->refusal_reason, sizeof h->refusal_reason, "%s", n->life.refused_run_id ? n->life.refusal : "");
  h->seq = n->last_seq;
  const double window_s = (now - n->rate_start_ns) * 1e-9;
  h->loop_rate_hz = n->rate_events > 0 && window_s > 0 ? n->rate_events / window_s : 0.0;
  n->rate_events = 0;
  n->rate_start_ns = now;
  h->deadline_missed_reader = cyc_reader_deadline_misses(n->dds.sensor);
  h->deadline_missed_writer = cyc_writer_deadline_misses(n->dds.command);
  h->rejected_inputs = n->rejected;
  memcpy(n->scratch, n->latency_us, sizeof(double) * (size_t)n->latency_n);
  qsort(n->scratch, (size_t)n->latency_n, sizeof(double), compare_doubles);
  h->latency_p50_us = percentile(n, 0.50);
  h->latency_p99_us = percentile(n, 0.99);
  h->latency_max_us = n->latency_max_us;
  h->f_hat[0] = n->cmd.f_hat_used[0];
  h->f_hat[1] = n->cmd.f_hat_used[1];
  h->compensation_on = n->last_out.compensation_on;
  h->controller_type = (uint8_t)n->ctl.type;
  h->compensation_mode = (uint8_t)n->ctl.mode;
  dds_write(n->dds.health, h);
  n->last_health_ns = now;
}

static void init_health(node *n) {
  aftc_msgs_ComponentHealth *h = &n->health;
  h->vehicle_id = n->o->vehicle_id;
  snprintf(h->component_name, sizeof h->component_name, "controller");
  if (gethostname(h->host, sizeof h->host - 1) != 0) snprintf(h->host, sizeof h->host, "unknown");
  h->pid = (int32_t)getpid();
}

int cyc_run_node(const cyc_options *o, const cyc_gains *g, volatile sig_atomic_t *stop) {
  node *n = calloc(1, sizeof *n);
  if (!n) return 1;
  n->o = o;
  char err[256];
  if (cyc_endpoints_create(&n->dds, o->domain, o->topic_prefix, o->vehicle_id, g->rate_hz, err, sizeof err) != 0) {
    say("error: %s", err);
    cyc_endpoints_delete(&n->dds);
    free(n);
    return 1;
  }
  cyc_controller_init(&n->ctl, g, &o->diagnosis, o->type, o->mode);
  n->gate.stale = (unsigned long long)o->estimate_stale_samples;
  n->gate.settle = (unsigned long long)o->settle_samples;
  n->life.rate_hz = g->rate_hz;
  init_health(n);
  n->rate_start_ns = monotonic_ns();
  say("controller up: domain %d, topic prefix '%s', vehicle %u, %g Hz", o->domain, o->topic_prefix, o->vehicle_id, g->rate_hz);
  while (!*stop) {
    dds_waitset_wait(n->dds.waitset, NULL, 0, DDS_MSECS(20));
    take_all(n, n->dds.mode, handle_mode);
    take_all(n, n->dds.run, handle_run);
    take_all(n, n->dds.estimate, handle_estimate);
    take_all(n, n->dds.sensor, handle_sample);
    drain(n);
    if (monotonic_ns() - n->last_health_ns >= 100000000LL) publish_health(n);
  }
  n->health.state = 4;
  snprintf(n->health.detail, sizeof n->health.detail, "stopping");
  dds_write(n->dds.health, &n->health);
  say("stopped cleanly (%llu commands, %llu rejected inputs, %llu stale estimates)", n->processed, n->rejected, n->stale);
  cyc_endpoints_delete(&n->dds);
  free(n);
  return 0;
}
