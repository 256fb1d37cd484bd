/* Interoperability probe: one Cyclone DDS writer on one of aftc's topics, in vehicle 1's
 * partition "vehicle_1", with one thing varied against aftc's contract (docs/interface.md); it
 * waits for the Fast DDS readers of the running aftc components and prints what matched:
 *
 *   matched=N incompatible=N policy=NAME   (the last incompatible QoS policy; none: there was none)
 *
 *   aftc-interop-probe CASE DOMAIN PREFIX [WAIT_S]
 *   CASE: fault_command_transient_local  the contract (reliable, transient local, keep last 64)
 *         fault_command_volatile         the same writer, volatile
 *         sensor_xcdr1                   the contract (reliable, volatile, keep last 16, XCDR1,
 *                                        deadline 3 ms: 3 periods at 1 kHz)
 *         sensor_no_deadline             the same writer offering no deadline
 *         sensor_xcdr2                   the same writer offering XCDR2 only
 *         sensor_unkeyed                 SensorSample's members without @key, same type name
 *         sensor_other_layout            another struct under the type name aftc_msgs::SensorSample
 *         sensor_readers                 no writer: the readers of <prefix>/sensor discovered, and
 *                                        how many of them announced XTypes type information
 *                                        (prints readers=N type_information=M)
 * Exit codes: 0 printed, 2 bad usage, 1 DDS failure. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aftc.h"
#include "probe_types.h"

static const char *kLoopback =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
    "</Interfaces><AllowMulticast>true</AllowMulticast></General></Domain></CycloneDDS>";

static const char *policy_name(uint32_t id) {
  static char text[16];
  switch (id) {
    case DDS_INVALID_QOS_POLICY_ID: return "none";
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DEADLINE_QOS_POLICY_ID: return "deadline";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "data_representation";
    default: snprintf(text, sizeof text, "%u", id); return text;
  }
}

/* The readers of `topic` seen in discovery after wait_s, and those with type information. */
static int count_readers(dds_entity_t p, const char *topic, double wait_s) {
  const dds_entity_t r = dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  dds_sleepfor((dds_duration_t)(wait_s * 1e9));
  void *samples[64] = {NULL};
  dds_sample_info_t infos[64];
  const int n = dds_read(r, samples, infos, 64, 64);
  int readers = 0, typed = 0;
  for (int i = 0; i < n; ++i) {
    dds_builtintopic_endpoint_t *e = samples[i];
    if (!infos[i].valid_data || strcmp(e->topic_name, topic) != 0) continue;
    const dds_typeinfo_t *info = NULL;
    ++readers;
    if (dds_builtintopic_get_endpoint_type_info(e, &info) == DDS_RETCODE_OK && info) ++typed;
  }
  if (n > 0) dds_return_loan(r, samples, n);
  printf("readers=%d type_information=%d\n", readers, typed);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: aftc-interop-probe CASE DOMAIN PREFIX [WAIT_S]\n");
    return 2;
  }
  const char *c = argv[1];
  const int domain = atoi(argv[2]);
  const double wait_s = argc > 4 ? atof(argv[4]) : 3.0;
  const int fault = strncmp(c, "fault_command_", 14) == 0;
  const dds_topic_descriptor_t *base = fault ? &aftc_msgs_FaultCommand_desc : &aftc_msgs_SensorSample_desc;
  if (!strcmp(c, "sensor_unkeyed")) base = &aftc_probe_UnkeyedSensorSample_desc;
  if (!strcmp(c, "sensor_other_layout")) base = &aftc_probe_OtherSensorSample_desc;
  /* The probe type under aftc's type name, without XTypes type information (as Fast DDS 2.9.1
   * sends none). */
  const struct dds_type_meta_ser none = {NULL, 0};
  const dds_topic_descriptor_t desc = {base->m_size, base->m_align, base->m_flagset & ~DDS_TOPIC_XTYPES_METADATA,
                                       base->m_nkeys, fault ? "aftc_msgs::FaultCommand" : "aftc_msgs::SensorSample",
                                       base->m_keys, base->m_nops, base->m_ops, base->m_meta, none, none,
                                       base->restrict_data_representation};
  const char *known[] = {"fault_command_transient_local", "fault_command_volatile", "sensor_xcdr1", "sensor_no_deadline", "sensor_xcdr2",
                         "sensor_unkeyed", "sensor_other_layout", "sensor_readers"};
  int ok = 0;
  for (size_t i = 0; i < sizeof known / sizeof known[0]; ++i) ok |= !strcmp(c, known[i]);
  if (!ok) {
    fprintf(stderr, "aftc-interop-probe: unknown case '%s'\n", c);
    return 2;
  }

  if (!getenv("CYCLONEDDS_URI")) dds_create_domain((dds_domainid_t)domain, kLoopback);
  const dds_entity_t p = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  char name[256];
  snprintf(name, sizeof name, "%s/%s", argv[3], fault ? "fault_command" : "sensor");
  if (!strcmp(c, "sensor_readers")) {
    const int rc = count_readers(p, name, wait_s);
    dds_delete(p);
    return rc;
  }
  const dds_entity_t t = dds_create_topic(p, &desc, name, NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, !strcmp(c, "fault_command_transient_local") ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, fault ? 64 : 16);
  const dds_data_representation_id_t rep = !strcmp(c, "sensor_xcdr2") ? DDS_DATA_REPRESENTATION_XCDR2 : DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &rep);
  if (!fault && strcmp(c, "sensor_no_deadline") != 0) dds_qset_deadline(q, DDS_MSECS(3));
  dds_qos_t *pq = dds_create_qos();
  dds_qset_partition1(pq, "vehicle_1");  /* vehicle 1's endpoints */
  const dds_entity_t pub = dds_create_publisher(p, pq, NULL);
  dds_delete_qos(pq);
  const dds_entity_t w = dds_create_writer(pub, t, q, NULL);
  dds_delete_qos(q);
  if (p < 0 || t < 0 || w < 0) {
    fprintf(stderr, "aftc-interop-probe: cannot create the writer: %s\n", dds_strretcode(w < 0 ? w : t < 0 ? t : p));
    return 1;
  }
  dds_publication_matched_status_t m = {0};
  dds_offered_incompatible_qos_status_t inc = {0};
  for (int i = 0; i < (int)(wait_s * 20); ++i) {  /* the whole wait: a later reader may still come */
    dds_sleepfor(DDS_MSECS(50));
  }
  dds_get_publication_matched_status(w, &m);
  dds_get_offered_incompatible_qos_status(w, &inc);
  printf("matched=%u incompatible=%u policy=%s\n", m.current_count, inc.total_count, policy_name(inc.last_policy_id));
  dds_delete(p);
  return 0;
}
