#pragma once
// The policy-gradient variation of PGA-ME as an operator-table entry ("pg"): each offspring
// is its parent team with some agents moved by Adam steps on -Q1(s, pi_1(o_1), ...,
// pi_N(o_N)) of the run's TD3 critic (MATD3: agent i differentiates only its own MLP, the
// other agents act by their current policies). The first pg slot of every batch is the
// greedy actor team instead (QDax's actor injection). The work is the run's GradientLearner
// (pga/pga_learner.h); this entry holds the name, stream and parameters (pg.*, td3.*).

#include "mixme/variation/operator.h"

namespace mixme {

// Table entry "pg": one parent, stream kPolicyGradient (the agent subset per offspring),
// every pg slot of a batch in one call. Needs a learner (a robot task; the config checks).
extern const OperatorDef kPolicyGradientOperator;

}  // namespace mixme
