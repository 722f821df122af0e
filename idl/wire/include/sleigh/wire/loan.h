// A loan of samples from dds_take/dds_read, returned however the scope is left (a conversion or
// a handler may throw). One guard for the server's inputs and the client's streams.
#pragma once

#include <dds/dds.h>

namespace sleigh::wire {

class Loan {
 public:
  Loan(dds_entity_t reader, void** buf, int n) : reader_(reader), buf_(buf), n_(n) {}
  ~Loan() {
    if (n_ > 0) dds_return_loan(reader_, buf_, n_);
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

 private:
  dds_entity_t reader_;
  void** buf_;
  int n_;
};

}  // namespace sleigh::wire
