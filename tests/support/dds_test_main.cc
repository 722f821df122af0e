// gtest main for tests that start DDS entities: refuses to run without CYCLONEDDS_URI (every DDS
// process of the test suite must use the project's loopback-only configuration), and reads the
// test's own DDS domain id from SLEIGH_TEST_DOMAIN (tests run in parallel, one domain each).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "dds_test_env.h"

namespace sleigh::testing {

int TestDomain() {
  const char* d = std::getenv("SLEIGH_TEST_DOMAIN");
  return d != nullptr ? std::atoi(d) : 0;
}

}  // namespace sleigh::testing

int main(int argc, char** argv) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || uri[0] == '\0') {
    std::fprintf(
        stderr,
        "refusing to start DDS: CYCLONEDDS_URI is not set; export "
        "CYCLONEDDS_URI=file://<repo>/server/config/cyclonedds-loopback.xml (tests/run.sh does)\n");
    return 2;
  }
  if (std::getenv("SLEIGH_TEST_DOMAIN") == nullptr) {
    std::fprintf(stderr, "SLEIGH_TEST_DOMAIN is not set (ctest sets a distinct domain per test)\n");
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
