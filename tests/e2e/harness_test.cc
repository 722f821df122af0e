// The harness itself: no DDS process is started without CYCLONEDDS_URI.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

TEST(Harness, RefusesToStartDdsProcessesWithoutCycloneUri) {
  const std::string uri = std::getenv("CYCLONEDDS_URI");
  unsetenv("CYCLONEDDS_URI");
  EXPECT_THROW(Process({Bin("sleighd")}), std::runtime_error);
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  // And the test binaries' main refuses too (this binary, run again without the variable).
  char self[4096] = {0};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const std::string command =
      std::string("env -u CYCLONEDDS_URI ") + self + " --gtest_filter=Harness.* > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace sleigh::testing
