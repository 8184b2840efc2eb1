#include "mixme/core/process.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "../support/common_test_names.h"
#include "mixme/core/utc_time.h"

namespace mixme {
namespace {

TEST(Process, ExitCodeAndCapturedStderr) {
  const ProcessResult r = run_process({"sh", "-c", "echo oops >&2; exit 3"}, true);
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(r.err, "oops\n");
  EXPECT_EQ(run_process({"true"}).status, 0);  // found on PATH
}

TEST(Process, SignalEndsWith128PlusIt) {
  EXPECT_EQ(run_process({"sh", "-c", "kill -9 $$"}).status, 128 + 9);
}

TEST(Process, AProgramThatCannotStartNamesItself) {
  try {
    run_process({"mixme-no-such-program"});
    FAIL() << "no SpawnError";
  } catch (const SpawnError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot run mixme-no-such-program"));
  }
}

TEST(Process, ExecutablePathIsThisTestProgram) {
  EXPECT_THAT(executable_path().filename().string(), HasSubstr("mixme_core_tests"));
}

TEST(UtcTime, IsoFormatByDefault) {
  EXPECT_TRUE(std::regex_match(utc_timestamp(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << utc_timestamp();
  EXPECT_TRUE(std::regex_match(utc_timestamp("%Y%m%dT%H%M%SZ"), std::regex(R"(\d{8}T\d{6}Z)")));
}

}  // namespace
}  // namespace mixme
