/* A client built from an older (or forged) IDL: writes one sleigh/request sample that ends
 * before its body union, on DDS domain ARGV[1], once a reader matches (10 s at most), then
 * lingers 2 s so that the sample is delivered. Exit 0 when written, 1 otherwise.
 *
 * libddsc 0.10.2 fills the missing union with its discriminator-0 case and, when that case was a
 * struct (OP_SPAWN: SpawnArgs, before OP_NONE), aborted the reading process: one such sample
 * killed sleighd (tests/fuzz/README.md, finding 2). e2e.OldIdl runs it against a live sleighd. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "old_request.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: old_request_writer DOMAIN\n");
    return 2;
  }
  const dds_entity_t p = dds_create_participant(atoi(argv[1]), NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t t = dds_create_topic(p, &sleigh_Request_desc, "sleigh/request", NULL, NULL);
  const dds_entity_t w = dds_create_writer(p, t, q, NULL);
  dds_delete_qos(q);
  if (p < 0 || t < 0 || w < 0) {
    fprintf(stderr, "old_request_writer: could not create the writer\n");
    return 1;
  }
  dds_publication_matched_status_t matched = {0};
  for (int i = 0; i < 100 && matched.current_count == 0; ++i) {
    dds_sleepfor(DDS_MSECS(100));
    dds_get_publication_matched_status(w, &matched);
  }
  if (matched.current_count == 0) {
    fprintf(stderr, "old_request_writer: no reader of sleigh/request matched\n");
    dds_delete(p);
    return 1;
  }
  sleigh_Request r;
  memset(&r, 0, sizeof r);
  r.client[0] = 7; /* a client GUID of its own: the reply is keyed by it */
  r.seq = 1;
  const dds_return_t rc = dds_write(w, &r);
  printf("matched readers: %u, write: %d\n", matched.current_count, rc);
  dds_sleepfor(DDS_SECS(2));
  dds_delete(p);
  return rc == DDS_RETCODE_OK ? 0 : 1;
}
