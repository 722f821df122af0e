/* Writes one sleigh/request sample without its body union on DDS domain ARGV[1] (default 221),
 * as a client with an older IDL would. libddsc 0.10.2 aborts the reading process (sleighd) in
 * dds_stream_read_sample. tests/fuzz/README.md, "Findings", says how to run it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "old_request.h"

int main(int argc, char **argv) {
  const int domain = argc > 1 ? atoi(argv[1]) : 221;
  const dds_entity_t p = dds_create_participant(domain, NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t t = dds_create_topic(p, &sleigh_Request_desc, "sleigh/request", NULL, NULL);
  const dds_entity_t w = dds_create_writer(p, t, q, NULL);
  if (p < 0 || t < 0 || w < 0) {
    fprintf(stderr, "could not create the writer\n");
    return 1;
  }
  dds_sleepfor(DDS_SECS(3)); /* discovery */
  dds_publication_matched_status_t matched;
  dds_get_publication_matched_status(w, &matched);
  sleigh_Request r;
  memset(&r, 0, sizeof r);
  r.client[0] = 7;
  r.seq = 1;
  printf("matched readers: %u, write: %d\n", matched.current_count, dds_write(w, &r));
  dds_sleepfor(DDS_SECS(2));
  dds_delete_qos(q);
  dds_delete(p);
  return 0;
}
