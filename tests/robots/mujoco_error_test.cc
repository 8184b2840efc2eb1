// MuJoCo's errors never wait for input or write MUJOCO_LOG.TXT: they throw MujocoError.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>

#include "mixme/robots/robot.h"

namespace mixme {
namespace {

TEST(MujocoErrors, ThrowInsteadOfWaitingForEnterOrWritingALog) {
  install_mujoco_handlers();
  const auto log = std::filesystem::current_path() / "MUJOCO_LOG.TXT";
  const bool had_log = std::filesystem::exists(log);
  try {
    mju_error("a test error");
    FAIL() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "MuJoCo error: a test error");
  }
  // A huge allocation inside MuJoCo reports through the same handler.
  EXPECT_THROW(mju_malloc(static_cast<std::size_t>(1) << 62), MujocoError);
  EXPECT_EQ(std::filesystem::exists(log), had_log);
}

}  // namespace
}  // namespace mixme
