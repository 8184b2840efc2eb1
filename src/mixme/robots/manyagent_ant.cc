#include "mixme/robots/manyagent_ant.h"

#include <string>
#include <vector>

#include "mixme/robots/ant_rules.h"
#include "mixme/robots/many_segment_mjcf.h"
#include "mixme/robots/segment_partition.h"

namespace mixme {
namespace {

// Gymnasium Ant-v5's rules (ant_rules.h; MaMuJoCo runs Ant-v5 on the generated body); v5's
// main body, body 1, is torso_0.
constexpr int kFrameSkip = 5;                     // timestep 0.01 -> dt 0.05
constexpr const char* kDefaultPartition = "2x3";  // MaMuJoCo's (FACMAC's) ManyAgent Ant
constexpr int kMaxSegments = 16;                  // two feet each, 32 descriptor bits
// Largest average backward speed (m/s) of torso_0 over an episode that min_reward_per_step
// allows for: about twice the fastest backward gait measured (1.09 m/s at 2x1, 0.97 at 2x3),
// rounded up to 0.5 m/s (docs/ROBOTS.md).
constexpr double kBackwardSpeedBound = 2.5;

class ManyAgentAnt final : public ant_v5::AntV5Robot {
 public:
  explicit ManyAgentAnt(const RobotOptions& options) {
    name_ = "manyagent_ant";
    const SegmentPartition partition =
        parse_segment_partition(options.partition.empty() ? kDefaultPartition : options.partition,
                                name_, 2, kMaxSegments, kMaxSegments);
    const int n = partition.segments();
    load_model_xml(many_segment_ant_mjcf(n), name_ + "_" + std::to_string(n), options);
    frame_skip_ = kFrameSkip;
    term_names_ = {"forward", "healthy", "control", "contact"};
    reward_reads_contact_forces_ = true;  // the contact cost is part of the v5 reward

    set_v5_full_view(options.contact_forces);
    const mjModel* m = model_.get();

    // MaMuJoCo's graph: per segment hip-ankle of each leg and hip1-hip2; the four hips of two
    // neighbouring segments form one hyperedge. Agent k owns segments k*S .. k*S+S-1.
    std::vector<std::vector<std::string>> agents(partition.agents);
    std::vector<std::string> feet, back_pair;
    for (int s = 0; s < n; ++s) {
      const std::string i = "_" + std::to_string(s);
      const std::vector<std::string> joints = {"hip1" + i, "ankle1" + i, "hip2" + i, "ankle2" + i};
      graph_.nodes.insert(graph_.nodes.end(), joints.begin(), joints.end());
      graph_.hyperedges.push_back({"ankle1" + i, "hip1" + i});
      graph_.hyperedges.push_back({"ankle2" + i, "hip2" + i});
      graph_.hyperedges.push_back({"hip1" + i, "hip2" + i});
      if (s > 0) {
        const std::string p = "_" + std::to_string(s - 1);
        graph_.hyperedges.push_back({"hip1" + p, "hip2" + p, "hip1" + i, "hip2" + i});
      }
      auto& agent = agents[s / partition.segments_per_agent];
      agent.insert(agent.end(), joints.begin(), joints.end());
      feet.push_back("foot1" + i);
      feet.push_back("foot2" + i);
      if (s == n - 1) back_pair = joints;
    }
    graph_.partitions = {{partition.name(), agents}};
    graph_.default_partition = partition.name();
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    // torso_0 height and orientation quaternion, then its linear and angular velocity.
    for (int i = 2; i < 7; ++i) graph_.globals.push_back({ObsField::kQpos, i});
    for (int i = 0; i < 6; ++i) graph_.globals.push_back({ObsField::kQvel, i});
    graph_.obsk = 1;

    set_feet(feet);
    set_leg(back_pair);  // leg dysfunction: both legs of the last segment

    // As Ant: forward >= -kBackwardSpeedBound on average, healthy >= 0, control <= 0.5 nu,
    // contact <= 5e-4 * 6 * (nbody - 1) (ant_rules.h).
    min_reward_per_step_ = ant_v5::min_reward_per_step(m, backward_bound(kBackwardSpeedBound));
  }

  // Ant-v5 from the model's own initial state (qpos0: torso_0 at 0.75 m, joints at 0).

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    add_reset_noise(d, rng);
  }
};

}  // namespace

std::unique_ptr<Robot> make_manyagent_ant(const RobotOptions& options) {
  return std::make_unique<ManyAgentAnt>(options);
}

}  // namespace mixme
