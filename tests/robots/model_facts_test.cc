// The Gymnasium v5 models' sizes, mass and timing, one row per robot: what each robot's own
// test used to list line by line. The robots' own tests keep what is particular to each
// (actuator names and gears, body masses, friction, the solver).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <ostream>
#include <string>

#include "mixme/robots/registry.h"
#include "mixme/robots/robot.h"

namespace mixme {
namespace {

struct ModelFacts {
  const char* robot;
  int nq, nv, nbody, nu;
  double total_mass;  // kg, within 1%
  double timestep;    // s, as the model file says
  int integrator;     // mjtIntegrator
  int frame_skip;
  double dt;  // timestep x frame_skip
};

// gtest names an instance by its robot (not by the bytes of the row).
void PrintTo(const ModelFacts& f, std::ostream* os) { *os << f.robot; }

constexpr ModelFacts kFacts[] = {
    {"hopper", 6, 6, 5, 3, 15.82, 0.002, mjINT_RK4, 4, 0.008},
    // Torso 3.665 + 2 x (thigh 4.058 + leg 2.781 + foot 3.167): capsules at density 1000.
    {"walker2d", 9, 9, 8, 6, 23.677, 0.002, mjINT_RK4, 4, 0.008},
    {"ant", 15, 14, 14, 8, 0.911, 0.01, mjINT_RK4, 5, 0.05},
    {"halfcheetah", 9, 9, 8, 6, 14.0, 0.01, mjINT_EULER, 5, 0.05},
    {"humanoid", 24, 23, 14, 17, 42.1, 0.003, mjINT_RK4, 5, 0.015},
};

class RobotModelFacts : public ::testing::TestWithParam<ModelFacts> {};

TEST_P(RobotModelFacts, ModelMatchesTheReference) {
  const ModelFacts& f = GetParam();
  const auto robot = make_robot(f.robot);
  const mjModel* m = robot->model();
  EXPECT_EQ(robot->name(), f.robot);
  EXPECT_EQ(m->nq, f.nq);
  EXPECT_EQ(m->nv, f.nv);
  EXPECT_EQ(m->nbody, f.nbody);
  EXPECT_EQ(m->nu, f.nu);
  EXPECT_NEAR(mj_getTotalmass(m), f.total_mass, 0.01 * f.total_mass);
  EXPECT_EQ(m->opt.timestep, f.timestep);
  EXPECT_EQ(m->opt.integrator, f.integrator);
  EXPECT_EQ(robot->frame_skip(), f.frame_skip);
  EXPECT_DOUBLE_EQ(robot->dt(), f.dt);
  EXPECT_EQ(mj_name2id(m, mjOBJ_GEOM, "floor"), 0);
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotModelFacts, ::testing::ValuesIn(kFacts),
                         [](const auto& info) { return std::string(info.param.robot); });

}  // namespace
}  // namespace mixme
