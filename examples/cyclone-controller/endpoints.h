/* The Cyclone DDS entities of the controller, with aftc's QoS (deploy/qos/aftc_qos.xml,
 * docs/interface.md): every endpoint reliable and XCDR1;
 *   sensor, estimate readers, command writer: volatile, keep last 16, deadline 3 loop periods
 *     and at least 3 ms (a writer must offer a deadline no longer than its readers request)
 *   mode_command, run_control readers: transient local, keep last 1
 *   health writer: transient local, keep last 1, deadline 500 ms
 * and all of them in the vehicle's partition "vehicle_<id>" (their publisher and subscriber). */
#ifndef CYC_ENDPOINTS_H
#define CYC_ENDPOINTS_H

#include <dds/dds.h>
#include <stddef.h>

typedef struct {
  dds_entity_t participant, waitset;
  dds_entity_t publisher, subscriber;       /* in the partition vehicle_<id> */
  dds_entity_t sensor, estimate, mode, run; /* readers */
  dds_entity_t command, health;             /* writers */
} cyc_endpoints;

/* Creates them on `domain` with topics "<prefix>/<name>", in the partition of `vehicle_id`.
 * Without CYCLONEDDS_URI in the environment the domain uses 127.0.0.1 only (as aftc's default
 * profile). Returns 0, or -1 with the reason in err. */
int cyc_endpoints_create(cyc_endpoints *e, int domain, const char *prefix, unsigned vehicle_id, double rate_hz,
                         char *err, size_t err_len);
void cyc_endpoints_delete(cyc_endpoints *e);

/* Data readers that have no writer yet. */
unsigned cyc_unmatched_readers(const cyc_endpoints *e);
unsigned long long cyc_reader_deadline_misses(dds_entity_t reader);
unsigned long long cyc_writer_deadline_misses(dds_entity_t writer);

#endif
