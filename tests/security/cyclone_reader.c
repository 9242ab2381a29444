/* A Cyclone DDS reader of ddmr's robot states on a secured domain (docs/security.md,
 * "Interoperability with ROS 2 and Cyclone DDS"): what rmw_cyclonedds would be, with an
 * enclave of a `ddmr keys` keystore, on loopback only. The type is generated from
 * lib/telemetry/idl/ddmr_telemetry.idl by Cyclone's idlc at build time.
 *
 * Usage: cyclone_reader DOMAIN KEYSTORE ENCLAVE ROBOT_ID COUNT TIMEOUT_S
 * Prints one line per sample of ROBOT_ID ("state robot=ID cycle=... x=... ..."), and exits
 * 0 once COUNT arrived, 1 when TIMEOUT_S passed first (with the number of writers matched),
 * 2 on a bad command line or when the secured participant or the reader cannot be made. */

#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ddmr_telemetry.h"

/* Loopback only, unicast discovery to the well-known ports of 127.0.0.1 (config/dds/loopback.xml
 * is the ddmr side): the test sees nothing of, and disturbs nothing on, the host's network. */
static const char* const kLoopback =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

static void set_file(dds_qos_t* qos, const char* property, const char* keystore,
                     const char* enclave, const char* file) {
  char uri[4096];
  snprintf(uri, sizeof uri, "file:%s/enclaves/%s/%s", keystore, enclave, file);
  dds_qset_prop(qos, property, uri);
}

/* Cyclone's builtin plugins (Debian's libddsc0debian ships them), with the six files ROS 2's
 * rmw layers take from the enclave's folder alone (SROS2's names; ddmr keys links the CA
 * and the governance there). */
static dds_qos_t* security_qos(const char* keystore, const char* enclave) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_prop(qos, "dds.sec.auth.library.path", "dds_security_auth");
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", "dds_security_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", "dds_security_ac");
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  set_file(qos, "dds.sec.auth.identity_ca", keystore, enclave, "identity_ca.cert.pem");
  set_file(qos, "dds.sec.auth.identity_certificate", keystore, enclave, "cert.pem");
  set_file(qos, "dds.sec.auth.private_key", keystore, enclave, "key.pem");
  set_file(qos, "dds.sec.access.permissions_ca", keystore, enclave, "permissions_ca.cert.pem");
  set_file(qos, "dds.sec.access.governance", keystore, enclave, "governance.p7s");
  set_file(qos, "dds.sec.access.permissions", keystore, enclave, "permissions.p7s");
  return qos;
}

int main(int argc, char** argv) {
  if (argc != 7) {
    fprintf(stderr, "usage: cyclone_reader DOMAIN KEYSTORE ENCLAVE ROBOT_ID COUNT TIMEOUT_S\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const char* robot = argv[4];
  const long count = strtol(argv[5], NULL, 10);
  const dds_time_t deadline = dds_time() + DDS_SECS(strtol(argv[6], NULL, 10));

  const dds_entity_t dom = dds_create_domain(domain, kLoopback);
  if (dom < 0) {
    fprintf(stderr, "cyclone_reader: domain %u: %s\n", (unsigned)domain, dds_strretcode(dom));
    return 2;
  }
  dds_qos_t* qos = security_qos(argv[2], argv[3]);
  const dds_entity_t participant = dds_create_participant(domain, qos, NULL);
  dds_delete_qos(qos);
  if (participant < 0) {
    fprintf(stderr, "cyclone_reader: cannot create a secured participant with enclave %s: %s\n",
            argv[3], dds_strretcode(participant));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &ddmr_telemetry_RobotState_desc,
                                              "ddmr/robot_state", NULL, NULL);
  /* ddmr's writer: best effort, volatile (lib/telemetry topics.hpp). */
  dds_qos_t* rqos = dds_create_qos();
  dds_qset_reliability(rqos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rqos, DDS_HISTORY_KEEP_LAST, 64);
  const dds_entity_t reader = topic < 0 ? topic : dds_create_reader(participant, topic, rqos, NULL);
  dds_delete_qos(rqos);
  if (reader < 0) {
    fprintf(stderr, "cyclone_reader: cannot read ddmr/robot_state: %s\n", dds_strretcode(reader));
    dds_delete(dom);
    return 2;
  }
  (void)dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t waitset = dds_create_waitset(participant);
  (void)dds_waitset_attach(waitset, reader, reader);

  long got = 0;
  while (got < count && dds_time() < deadline) {
    (void)dds_waitset_wait_until(waitset, NULL, 0, deadline);
    void* samples[16] = {NULL};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n && got < count; ++i) {
      const ddmr_telemetry_RobotState* s = samples[i];
      if (!infos[i].valid_data || s->robot_id == NULL || strcmp(s->robot_id, robot) != 0) {
        continue;
      }
      ++got;
      printf(
          "state robot=%s cycle=%llu t=%.3f progress=%.4f x=%.4f y=%.4f theta=%.4f v=%.4f "
          "e=%.5f run_state=%d link=%d\n",
          s->robot_id, (unsigned long long)s->cycle, s->t_s, s->progress, s->x_m, s->y_m,
          s->theta_rad, s->v_m_s, s->e_m, (int)s->run_state, (int)s->link_health);
    }
    if (n > 0) {
      (void)dds_return_loan(reader, samples, n);
    }
  }
  fflush(stdout);
  dds_subscription_matched_status_t matched;
  (void)dds_get_subscription_matched_status(reader, &matched);
  dds_delete(dom);
  if (got < count) {
    fprintf(stderr, "cyclone_reader: %ld of %ld samples of '%s' in %s s (%u writers matched)\n",
            got, count, robot, argv[6], (unsigned)matched.current_count);
    return 1;
  }
  return 0;
}
