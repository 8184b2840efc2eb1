// Table-driven checks: every operator of the operator table, present or future, gets these
// tests without writing any (docs/EXTENDING.md).

#include "mixme/variation/operator_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "line_archive.h"
#include "mixme/archive/grid.h"
#include "mixme/core/error.h"
#include "mixme/emitter/emitter.h"
#include "mixme/emitter/method.h"

namespace mixme {
namespace {

// A 1-D grid archive of `cells` cells whose cell c holds a team with distinct genes.
std::unique_ptr<Archive> make_archive(const TeamLayout& layout, std::size_t cells) {
  return test_support::line_archive(layout, cells, cells,
                                    [](std::size_t c, std::vector<Gene>& genes) {
                                      Rng rng(1000 + c);
                                      for (auto& g : genes) {
                                        g = static_cast<Gene>(rng.uniform(-1.0, 1.0));
                                      }
                                    });
}

Proportions only(std::size_t k) {
  Proportions p;
  p.share.fill(0.0);
  p.share[k] = 1.0;
  return p;
}

bool same(const TeamBatch& a, std::size_t slot_a, const TeamBatch& b, std::size_t slot_b) {
  return std::memcmp(a.team(slot_a), b.team(slot_b), a.layout().total() * sizeof(Gene)) == 0;
}

TEST(OperatorTable, NamesParamsAndStreamsAreDistinct) {
  std::set<std::string> names, keys;
  std::set<std::uint64_t> purposes;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const OperatorDef* def = &operator_def(k);
    EXPECT_TRUE(names.insert(def->name).second) << def->name;
    EXPECT_TRUE(purposes.insert(static_cast<std::uint64_t>(def->purpose)).second) << def->name;
    EXPECT_NE(def->make, nullptr) << def->name;
    EXPECT_GE(def->max_group, 1u) << def->name;
    EXPECT_GE(def->min_agents, 1u) << def->name;
    for (const OperatorParam& p : def->params) {
      EXPECT_TRUE(keys.insert(p.key).second) << p.key;
      // The default (the VariationParams field's initial value) is valid.
      EXPECT_EQ(param_error(p, VariationParams{}.*p.field), "") << p.key;
    }
  }
  EXPECT_EQ(names.size(), num_operators());
  for (const auto& n : operator_names()) EXPECT_EQ(operator_name(parse_operator(n)), n);
  EXPECT_THAT(
      [] {
        try {
          parse_operator("cmaes");
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr(join_choices(operator_names())));
}

TEST(OperatorTable, ExistingOperatorsKeepTheirOrderAndStreams) {
  // Part of the reproducibility contract: slots are laid out in table order and each
  // operator draws from its own purpose (core/rng.h).
  ASSERT_GE(kNumOperators, 3u);
  EXPECT_STREQ(kOperatorTable[0]->name, "mutation");
  EXPECT_STREQ(kOperatorTable[1]->name, "isoline");
  EXPECT_STREQ(kOperatorTable[2]->name, "crossover");
  EXPECT_EQ(static_cast<int>(kOperatorTable[0]->purpose), 3);
  EXPECT_EQ(static_cast<int>(kOperatorTable[1]->purpose), 4);
  EXPECT_EQ(static_cast<int>(kOperatorTable[2]->purpose), 5);
  EXPECT_EQ(kOperatorTable[0]->parents, 1u);
  EXPECT_EQ(kOperatorTable[1]->parents, 2u);
  EXPECT_EQ(kOperatorTable[2]->parents, 0u);  // one per agent
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(kOperatorTable[k]->always_in_metrics);
}

TEST(OperatorTable, AnOperatorThatNeedsALearnerRefusesToWorkWithoutOne) {
  const TeamLayout layout({4});
  std::vector<Gene> parent(4, 0.5f), child(4, 0.0f);
  const Gene* parents[] = {parent.data()};
  Gene* children[] = {child.data()};
  const VariationParams params;
  Rng rng(1);
  for (const OperatorDef* def : kOperatorTable) {
    if (!def->needs_learner) continue;
    EXPECT_THROW(def->make({1, 1, parents, children, &layout, &params, &rng}), std::logic_error)
        << def->name;
  }
}

TEST(OperatorTable, ParamErrorNamesKeyAndRange) {
  for (const OperatorParam* p : operator_params()) {
    const double bad = std::isinf(p->low) ? NAN : p->low - 1.0;
    const std::string error = param_error(*p, bad);
    EXPECT_THAT(error, HasSubstr(p->key));
    EXPECT_THAT(error, HasSubstr(range_text(*p)));
    VariationParams params;
    params.*(p->field) = bad;
    EXPECT_THROW(validate(params), InputError) << p->key;
  }
}

class EveryOperator : public ::testing::TestWithParam<std::size_t> {
 protected:
  const OperatorDef& def() const { return operator_def(GetParam()); }
  // A layout with enough agents for the operator.
  TeamLayout layout() const { return TeamLayout({40, 30, 30}); }
};

TEST_P(EveryOperator, SplitGivesItTheWholeBatchAndItsShareInMixes) {
  const Emitter alone({}, only(GetParam()));
  for (std::size_t batch : {1u, 7u, 64u}) {
    const auto counts = alone.split(batch);
    for (std::size_t k = 0; k < num_operators(); ++k) {
      EXPECT_EQ(counts[k], k == GetParam() ? batch : 0u) << def().name << " " << batch;
    }
  }
  Proportions even;
  even.share.fill(1.0);
  const auto counts = Emitter({}, even).split(10 * num_operators());
  for (std::size_t k = 0; k < num_operators(); ++k) EXPECT_EQ(counts[k], 10u);
}

TEST_P(EveryOperator, ShareIsCheckedUnderItsMixKey) {
  Proportions p;
  p.share[GetParam()] = -1.0;
  EXPECT_THAT(error_of([&] { Emitter e({}, p); }), HasSubstr(std::string("mix.") + def().name));
}

TEST_P(EveryOperator, OffspringDependOnlyOnSeedIterationSlotAndArchive) {
  if (def().needs_learner)
    GTEST_SKIP() << "needs a gradient learner: tests/experiment/pga_run_test.cc";
  const auto archive = make_archive(layout(), 30);
  const auto copy = make_archive(layout(), 30);
  const Emitter e({}, only(GetParam()));
  TeamBatch a, b, c;
  std::vector<Operator> ops_a, ops_b, ops_c;
  e.ask(*archive, 5, 3, 12, &a, &ops_a);
  e.ask(*copy, 1, 1, 5, &b, &ops_b);  // other history and a stale buffer
  e.ask(*copy, 5, 3, 20, &b, &ops_b);
  for (std::size_t s = 0; s < 12; ++s) {
    EXPECT_EQ(ops_a[s], GetParam());
    EXPECT_TRUE(same(a, s, b, s)) << def().name << " slot " << s;  // batch size is irrelevant
  }
  e.ask(*archive, 5, 4, 12, &c, &ops_c);  // another iteration
  std::size_t differ = 0;
  for (std::size_t s = 0; s < 12; ++s) differ += !same(a, s, c, s);
  EXPECT_GT(differ, 0u) << def().name;
}

TEST_P(EveryOperator, ChildrenComeFromTheirParentsStreamAndOperator) {
  if (def().needs_learner)
    GTEST_SKIP() << "needs a gradient learner: tests/experiment/pga_run_test.cc";
  // Rebuild slot s by hand from the contract: parents from stream (seed, kParents, it, s),
  // the operator's draws from stream (seed, purpose, it, s).
  const auto archive = make_archive(layout(), 30);
  const Emitter e({}, only(GetParam()));
  TeamBatch out;
  std::vector<Operator> ops;
  const std::uint64_t seed = 8, iteration = 6;
  e.ask(*archive, seed, iteration, 10, &out, &ops);
  const std::size_t num_parents = def().parents == 0 ? layout().num_agents() : def().parents;
  VariationParams params;
  for (std::size_t s = 0; s < 10; ++s) {
    Rng parent_rng = Rng::stream(seed, Purpose::kParents, iteration, s);
    std::vector<const Gene*> parents;
    for (std::size_t p = 0; p < num_parents; ++p) {
      parents.push_back(archive->team(archive->sample(parent_rng)));
    }
    std::vector<Gene> child(layout().total());
    Gene* child_ptr = child.data();
    Rng rng = Rng::stream(seed, def().purpose, iteration, s);
    const TeamLayout l = layout();
    def().make({1, num_parents, parents.data(), &child_ptr, &l, &params, &rng});
    EXPECT_EQ(0, std::memcmp(child.data(), out.team(s), child.size() * sizeof(Gene)))
        << def().name << " slot " << s;
  }
}

TEST_P(EveryOperator, TooFewAgentsIsAnInputErrorNamingItsKey) {
  const Emitter e({}, only(GetParam()));
  if (def().min_agents <= 1) {
    EXPECT_NO_THROW(e.check_layout(TeamLayout({10})));
    return;
  }
  try {
    e.check_layout(TeamLayout({10}));
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr(std::string("mix.") + def().name));
  }
}

INSTANTIATE_TEST_SUITE_P(Table, EveryOperator, ::testing::Range<std::size_t>(0, num_operators()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           return std::string(operator_def(info.param).name);
                         });

TEST(ReportedOperators, PapersThreeAlwaysOthersWhenUsed) {
  EXPECT_EQ(reported_operators(Proportions{}), (std::vector<Operator>{0, 1, 2}));
  EXPECT_EQ(reported_operators(default_proportions(Method::kNaive)),
            (std::vector<Operator>{0, 1, 2}));
  Proportions with_gaussian = default_proportions(Method::kNaive);
  with_gaussian.share[parse_operator("gaussian")] = 0.5;
  EXPECT_EQ(reported_operators(with_gaussian),
            (std::vector<Operator>{0, 1, 2, parse_operator("gaussian")}));
}

}  // namespace
}  // namespace mixme
