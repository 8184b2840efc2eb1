#include "mixme/robots/manyagent_swimmer.h"

#include <string>
#include <vector>

#include "mixme/robots/forward_control_rules.h"
#include "mixme/robots/many_segment_mjcf.h"
#include "mixme/robots/reset_noise.h"
#include "mixme/robots/segment_partition.h"

namespace mixme {
namespace {

// Gymnasium Swimmer-v5 constants (MaMuJoCo runs Swimmer-v5 on the generated body).
constexpr int kFrameSkip = 4;                      // timestep 0.01 -> dt 0.04
constexpr double kForwardWeight = 1.0;             // forward_reward_weight
constexpr double kControlWeight = 1e-4;            // ctrl_cost_weight
constexpr double kResetNoise = 0.1;                // qpos += U(-0.1, 0.1), qvel += U(-0.1, 0.1)
constexpr const char* kDefaultPartition = "10x2";  // MaMuJoCo's (FACMAC's) ManyAgent Swimmer
constexpr int kMaxSegments = 32;                   // the longest body the offset was measured on
constexpr int kMaxAgents = 32;                     // one descriptor bit per agent
// Largest average backward torso speed (m/s) over an episode that min_reward_per_step allows
// for, for n segments: a longer swimmer swims faster, so the bound grows with n. It is about
// twice the fastest backward swimming measured at 4 and 32 segments (0.21 and 0.70 m/s;
// docs/ROBOTS.md), 0.43 and 1.69 m/s there.
double backward_speed_bound(int segments) { return 0.25 + 0.045 * segments; }

class ManyAgentSwimmer final : public ForwardControlRobot {
 public:
  explicit ManyAgentSwimmer(const RobotOptions& options)
      : ForwardControlRobot(kForwardWeight, kControlWeight) {
    name_ = "manyagent_swimmer";
    const SegmentPartition partition =
        parse_segment_partition(options.partition.empty() ? kDefaultPartition : options.partition,
                                name_, 2, kMaxSegments, kMaxAgents);
    const int n = partition.segments();
    load_model_xml(many_segment_swimmer_mjcf(n), name_ + "_" + std::to_string(n), options);
    frame_skip_ = kFrameSkip;
    term_names_ = {"forward", "control"};

    const mjModel* m = model_.get();
    // v5 observation: qpos[2:] (root angle, the n joints), then qvel (all n + 3), unclipped.
    full_view_.name = name_;
    for (int i = 2; i < m->nq; ++i) full_view_.observation.push_back({ObsField::kQpos, i});
    for (int i = 0; i < m->nv; ++i) full_view_.observation.push_back({ObsField::kQvel, i});
    for (int a = 0; a < m->nu; ++a) full_view_.actuators.push_back(a);

    // MaMuJoCo: the joints form a chain, agent k owns joints k*S .. k*S+S-1, no globals.
    for (int i = 0; i < n; ++i) graph_.nodes.push_back("rot" + std::to_string(i));
    for (int i = 0; i + 1 < n; ++i)
      graph_.hyperedges.push_back({graph_.nodes[i], graph_.nodes[i + 1]});
    std::vector<std::vector<std::string>> agents(partition.agents);
    for (int i = 0; i < n; ++i) agents[i / partition.segments_per_agent].push_back(graph_.nodes[i]);
    graph_.partitions = {{partition.name(), agents}};
    graph_.default_partition = partition.name();
    graph_.categories = {{ObsField::kQpos, ObsField::kQvel}, {ObsField::kQpos}};
    graph_.obsk = 1;

    // Descriptor: agent k's section bends left when the sum of its joint angles, each signed by
    // its joint's axis (MaMuJoCo alternates the inner axes), is positive.
    section_.resize(partition.agents);
    for (int i = 0; i < n; ++i) {
      const int joint = mj_name2id(m, mjOBJ_JOINT, graph_.nodes[i].c_str());
      section_[i / partition.segments_per_agent].push_back(
          {m->jnt_qposadr[joint], m->jnt_axis[3 * joint + 2]});
    }
    for (int k = 0; k < partition.agents; ++k)
      event_names_.push_back("agent_" + std::to_string(k) + "_bends_left");

    // Segment weakness: the head agent's joints (the first S).
    set_leg(agents.front());

    // One step's reward is forward - control with
    //   forward >= -backward_speed_bound(n) on average over an episode (the forward terms of an
    //            episode telescope to its x displacement / dt),
    //   control <= 1e-4 * nu * 1^2 for actions in the ctrlrange [-1, 1] (policy outputs),
    // so episode_length * -min_reward_per_step keeps an episode's return non-negative.
    min_reward_per_step_ =
        -(kForwardWeight * backward_bound(backward_speed_bound(n)) + kControlWeight * m->nu);
  }

 protected:
  void reset_state(mjData* d, Rng& rng) const override {
    mj_resetData(model_.get(), d);
    apply_reset_noise(model_.get(), d, rng, kResetNoise, kResetNoise, VelocityNoise::kUniform);
  }

  // Swimmer-v5's step, plus the descriptor: bit k = agent k's section bends left.
  StepResult step_rules(mjData* d, const double* action, double* terms) const override {
    StepResult result = ForwardControlRobot::step_rules(d, action, terms);
    if (result.diverged) return result;
    for (std::size_t k = 0; k < section_.size(); ++k) {
      double bend = 0.0;
      for (const SignedJoint& j : section_[k]) bend += j.sign * d->qpos[j.qpos];
      if (bend > 0.0) result.event_mask |= 1u << k;
    }
    return result;
  }

 private:
  struct SignedJoint {
    int qpos;     // qpos address of the hinge
    double sign;  // z component of its axis (+1 or -1)
  };
  std::vector<std::vector<SignedJoint>> section_;  // per agent
};

}  // namespace

std::unique_ptr<Robot> make_manyagent_swimmer(const RobotOptions& options) {
  return std::make_unique<ManyAgentSwimmer>(options);
}

}  // namespace mixme
