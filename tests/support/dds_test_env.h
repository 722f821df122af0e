// Environment of DDS tests (see dds_test_main.cc).
#pragma once

namespace sleigh::testing {

// The DDS domain id ctest gave this test binary (SLEIGH_TEST_DOMAIN).
int TestDomain();

}  // namespace sleigh::testing
