#include "endpoints.h"

#include <stdio.h>
#include <stdlib.h>

#include "aftc.h"

/* The domain of aftc's default profile: UDP on the loopback interface only. */
static const char *kLoopbackConfig =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
    "</Interfaces><AllowMulticast>true</AllowMulticast></General></Domain></CycloneDDS>";

enum { PERIODIC, STATE_COMMAND, HEALTH };

static dds_qos_t *qos_of(int kind, double rate_hz) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  if (kind == PERIODIC) {
    const double seconds = 3.0 / rate_hz > 3e-3 ? 3.0 / rate_hz : 3e-3;
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
    dds_qset_deadline(q, (dds_duration_t)(seconds * 1e9));
  } else {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    if (kind == HEALTH) dds_qset_deadline(q, DDS_MSECS(500));
  }
  return q;
}

static dds_entity_t topic_of(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *prefix, const char *name) {
  char full[256];
  snprintf(full, sizeof full, "%s/%s", prefix, name);
  return dds_create_topic(p, desc, full, NULL, NULL);
}

/* A reader (attached to the waitset, woken by data) or a writer on "<prefix>/<name>". */
static dds_entity_t endpoint_of(const cyc_endpoints *e, int reader, const dds_topic_descriptor_t *desc,
                                const char *prefix, const char *name, int kind, double rate_hz) {
  const dds_entity_t t = topic_of(e->participant, desc, prefix, name);
  if (t < 0) return t;
  dds_qos_t *q = qos_of(kind, rate_hz);
  const dds_entity_t x = reader ? dds_create_reader(e->subscriber, t, q, NULL) : dds_create_writer(e->publisher, t, q, NULL);
  dds_delete_qos(q);
  if (reader && x >= 0) {
    dds_set_status_mask(x, DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(e->waitset, x, x);
  }
  return x;
}

int cyc_endpoints_create(cyc_endpoints *e, int domain, const char *prefix, unsigned vehicle_id, double rate_hz,
                         char *err, size_t err_len) {
  if (!getenv("CYCLONEDDS_URI")) {
    const dds_entity_t d = dds_create_domain((dds_domainid_t)domain, kLoopbackConfig);
    if (d < 0) {
      snprintf(err, err_len, "cannot create DDS domain %d: %s", domain, dds_strretcode(d));
      return -1;
    }
  }
  e->participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (e->participant < 0) {
    snprintf(err, err_len, "cannot create a participant on domain %d: %s", domain, dds_strretcode(e->participant));
    return -1;
  }
  e->waitset = dds_create_waitset(e->participant);
  char partition[32];
  snprintf(partition, sizeof partition, "vehicle_%u", vehicle_id);  /* aftc's vehicle partition */
  dds_qos_t *pq = dds_create_qos();
  dds_qset_partition1(pq, partition);
  e->publisher = dds_create_publisher(e->participant, pq, NULL);
  e->subscriber = dds_create_subscriber(e->participant, pq, NULL);
  dds_delete_qos(pq);
  if (e->publisher < 0 || e->subscriber < 0) {
    snprintf(err, err_len, "cannot create the publisher and subscriber of partition %s", partition);
    return -1;
  }
  e->sensor = endpoint_of(e, 1, &aftc_msgs_SensorSample_desc, prefix, "sensor", PERIODIC, rate_hz);
  e->estimate = endpoint_of(e, 1, &aftc_msgs_FaultEstimate_desc, prefix, "estimate", PERIODIC, rate_hz);
  e->mode = endpoint_of(e, 1, &aftc_msgs_ModeCommand_desc, prefix, "mode_command", STATE_COMMAND, rate_hz);
  e->run = endpoint_of(e, 1, &aftc_msgs_RunControl_desc, prefix, "run_control", STATE_COMMAND, rate_hz);
  e->command = endpoint_of(e, 0, &aftc_msgs_ForceCommand_desc, prefix, "command", PERIODIC, rate_hz);
  e->health = endpoint_of(e, 0, &aftc_msgs_ComponentHealth_desc, prefix, "health", HEALTH, rate_hz);
  const dds_entity_t all[] = {e->waitset, e->sensor, e->estimate, e->mode, e->run, e->command, e->health};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) {
    if (all[i] < 0) {
      snprintf(err, err_len, "cannot create the endpoints on topic prefix '%s': %s", prefix, dds_strretcode(all[i]));
      return -1;
    }
  }
  return 0;
}

void cyc_endpoints_delete(cyc_endpoints *e) {
  if (e->participant > 0) dds_delete(e->participant);
  e->participant = 0;
}

unsigned cyc_unmatched_readers(const cyc_endpoints *e) {
  const dds_entity_t readers[] = {e->sensor, e->estimate, e->mode, e->run};
  unsigned n = 0;
  for (size_t i = 0; i < sizeof readers / sizeof readers[0]; ++i) {
    dds_subscription_matched_status_t s;
    if (dds_get_subscription_matched_status(readers[i], &s) != DDS_RETCODE_OK || s.current_count == 0) ++n;
  }
  return n;
}

unsigned long long cyc_reader_deadline_misses(dds_entity_t reader) {
  dds_requested_deadline_missed_status_t s;
  return dds_get_requested_deadline_missed_status(reader, &s) == DDS_RETCODE_OK ? s.total_count : 0;
}

unsigned long long cyc_writer_deadline_misses(dds_entity_t writer) {
  dds_offered_deadline_missed_status_t s;
  return dds_get_offered_deadline_missed_status(writer, &s) == DDS_RETCODE_OK ? s.total_count : 0;
}
