/* aftc-cyclone-controller: aftc's controller (Controller I and the fault compensation of
 * Controller II) as a C program over Eclipse Cyclone DDS, built from idl/aftc.idl and the
 * sampled gains of a gains file alone. It takes aftc-controller's place on the bus: the plant,
 * observer and supervisor see it as their controller. A template for one's own controller.
 *
 *   aftc-cyclone-controller --gains gains.json [--domain N] [--topic-prefix P] [--vehicle-id V]
 *       [--controller passive|I|II] [--compensation auto|on|off]
 *       [--signal f_hat|residual] [--on-threshold U] [--off-threshold U] [--confirm-samples N]
 *       [--release-s S] [--fade-s S] [--estimate-stale-samples N] [--settle-samples N]
 *
 * Exit codes: 0 stopped cleanly (SIGINT/SIGTERM), 1 DDS failure, 2 bad usage or gains file. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gains.h"
#include "node.h"

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static const char *kUsage =
    "usage: aftc-cyclone-controller --gains gains.json [options]\n"
    "  --gains FILE                 gains file in JSON (aftc-design --out gains.json); its sampled\n"
    "                               controller and rate are used\n"
    "  --domain N                   DDS domain id (0)\n"
    "  --topic-prefix P             topics are P/<name> (aftc)\n"
    "  --vehicle-id V               vehicle (1)\n"
    "  --controller passive|I|II    until a run control or mode command says otherwise (II)\n"
    "  --compensation auto|on|off   (auto)\n"
    "  --signal f_hat|residual      diagnosis signal (f_hat); the diagnosis options are the\n"
    "  --on-threshold U             scenario's `diagnosis` section: 0.25, 0.1, 5, 0.5 s, 0 s\n"
    "  --off-threshold U\n"
    "  --confirm-samples N\n"
    "  --release-s S\n"
    "  --fade-s S\n"
    "  --estimate-stale-samples N   realtime: an older estimate counts as lost (5)\n"
    "  --settle-samples N           fresh estimates before compensating again after a loss (500)\n"
    "Without CYCLONEDDS_URI it uses UDP on 127.0.0.1 only, as aftc's default QoS profile.\n";

static int usage_error(const char *option, const char *value, const char *reason) {
  fprintf(stderr, "aftc-cyclone-controller: error: option --%s = '%s': %s\n", option, value, reason);
  return 2;
}

static int to_double(const char *text, double *out) {
  char *end = NULL;
  errno = 0;
  *out = strtod(text, &end);
  return errno == 0 && end != text && *end == '\0' && isfinite(*out);
}

static int to_int(const char *text, long lo, long hi, int *out) {
  char *end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return 0;
  *out = (int)v;
  return 1;
}

static int index_of(const char *text, const char *const names[], int count) {
  for (int i = 0; i < count; ++i) {
    if (strcmp(text, names[i]) == 0) return i;
  }
  return -1;
}

/* One option; returns 0, or the exit code of a bad value. */
static int apply_option(cyc_options *o, const char *name, const char *v) {
  static const char *const types[] = {"passive", "I", "II"}, *const modes[] = {"auto", "on", "off"};
  static const char *const signals[] = {"f_hat", "residual"};
  int i = 0;
  cyc_diagnosis *d = &o->diagnosis;
  if (!strcmp(name, "gains")) o->gains_path = v;
  else if (!strcmp(name, "topic-prefix")) o->topic_prefix = v;
  else if (!strcmp(name, "domain")) return to_int(v, 0, 232, &o->domain) ? 0 : usage_error(name, v, "must be an integer in 0..232");
  else if (!strcmp(name, "vehicle-id")) {
    if (!to_int(v, 0, 1000000, &i)) return usage_error(name, v, "must be an integer in 0..1000000");
    o->vehicle_id = (unsigned)i;
  } else if (!strcmp(name, "controller")) {
    if ((i = index_of(v, types, 3)) < 0) return usage_error(name, v, "must be passive, I or II");
    o->type = (cyc_type)i;
  } else if (!strcmp(name, "compensation")) {
    if ((i = index_of(v, modes, 3)) < 0) return usage_error(name, v, "must be auto, on or off");
    o->mode = (cyc_mode)i;
  } else if (!strcmp(name, "signal")) {
    if ((i = index_of(v, signals, 2)) < 0) return usage_error(name, v, "must be f_hat or residual");
    d->use_residual = i;
  } else if (!strcmp(name, "confirm-samples")) {
    if (!to_int(v, 1, 100000, &d->confirm_samples)) return usage_error(name, v, "must be an integer in 1..100000");
  } else if (!strcmp(name, "estimate-stale-samples")) {
    if (!to_int(v, 1, 1000, &o->estimate_stale_samples)) return usage_error(name, v, "must be an integer in 1..1000");
  } else if (!strcmp(name, "settle-samples")) {
    if (!to_int(v, 1, 1000000, &o->settle_samples)) return usage_error(name, v, "must be an integer in 1..1000000");
  } else {
    double x = 0;
    if (!to_double(v, &x)) return usage_error(name, v, "must be a finite number");
    if (!strcmp(name, "on-threshold")) d->on_threshold = x;
    else if (!strcmp(name, "off-threshold")) d->off_threshold = x;
    else if (!strcmp(name, "release-s")) d->release_s = x;
    else d->fade_s = x;
  }
  return 0;
}

static int parse(int argc, char **argv, cyc_options *o) {
  static const struct option longs[] = {
      {"gains", 1, 0, 0},         {"domain", 1, 0, 0},        {"topic-prefix", 1, 0, 0},
      {"vehicle-id", 1, 0, 0},    {"controller", 1, 0, 0},    {"compensation", 1, 0, 0},
      {"signal", 1, 0, 0},        {"on-threshold", 1, 0, 0},  {"off-threshold", 1, 0, 0},
      {"confirm-samples", 1, 0, 0}, {"release-s", 1, 0, 0},   {"fade-s", 1, 0, 0},
      {"estimate-stale-samples", 1, 0, 0}, {"settle-samples", 1, 0, 0}, {"help", 0, 0, 'h'},
      {0, 0, 0, 0}};
  int index = 0, c;
  while ((c = getopt_long(argc, argv, "h", longs, &index)) != -1) {
    if (c == 'h') {
      fputs(kUsage, stdout);
      return 0;
    }
    if (c != 0) return 2; /* getopt printed why */
    const int rc = apply_option(o, longs[index].name, optarg);
    if (rc) return rc;
  }
  if (optind < argc) return usage_error("", argv[optind], "unexpected argument");
  if (!o->gains_path) {
    fprintf(stderr, "aftc-cyclone-controller: error: --gains FILE is required\n%s", kUsage);
    return 2;
  }
  const char *problem = cyc_diagnosis_problem(&o->diagnosis);
  if (problem) {
    fprintf(stderr, "aftc-cyclone-controller: error: diagnosis options: %s\n", problem);
    return 2;
  }
  return -1;
}

int main(int argc, char **argv) {
  cyc_options o = {NULL, 0, "aftc", 1, CYC_II, CYC_AUTO, {0}, 5, 500};
  cyc_diagnosis_defaults(&o.diagnosis);
  const int rc = parse(argc, argv, &o);
  if (rc >= 0) return rc;
  static cyc_gains gains;
  char err[512];
  if (cyc_load_gains(o.gains_path, &gains, err, sizeof err) != 0) {
    fprintf(stderr, "aftc-cyclone-controller: error: %s\n", err);
    return 2;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  return cyc_run_node(&o, &gains, &g_stop);
}
