#include "mixme/emitter/emitter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "../support/input_error.h"
#include "line_archive.h"
#include "mixme/archive/grid.h"
#include "mixme/core/error.h"
#include "mixme/emitter/method.h"

namespace mixme {
namespace {

using ::testing::HasSubstr;

// A 1-D grid archive of `cells` cells whose cell c holds a team with genes c + g / 100.
std::unique_ptr<Archive> make_archive(const TeamLayout& layout, std::size_t cells,
                                      std::size_t filled) {
  return test_support::line_archive(layout, cells, filled,
                                    [](std::size_t c, std::vector<Gene>& genes) {
                                      for (std::size_t g = 0; g < genes.size(); ++g) {
                                        genes[g] = static_cast<Gene>(0.01 * c + 0.0001 * g);
                                      }
                                    });
}

std::string error_of(const VariationParams& params, const Proportions& proportions) {
  try {
    Emitter e(params, proportions);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EmitterSplit, LargestRemainderInOperatorOrder) {
  const Emitter mixme({}, default_proportions(Method::kMixMe));
  using Counts = std::array<std::size_t, kMaxOperators>;
  EXPECT_EQ(mixme.split(555), (Counts{185, 185, 185, 0, 0}));
  EXPECT_EQ(mixme.split(10), (Counts{4, 3, 3, 0, 0}));
  EXPECT_EQ(mixme.split(11), (Counts{4, 4, 3, 0, 0}));
  EXPECT_EQ(mixme.split(1), (Counts{1, 0, 0, 0, 0}));
  const Emitter naive({}, default_proportions(Method::kNaive));
  EXPECT_EQ(naive.split(7), (Counts{4, 3, 0, 0, 0}));
  const Emitter code_split({}, {0.4, 0.3, 0.3});
  EXPECT_EQ(code_split.split(4096), (Counts{1638, 1229, 1229, 0, 0}));  // 1638.4, 1228.8 x2
  EXPECT_EQ(code_split.split(10), (Counts{4, 3, 3, 0, 0}));
  const Emitter iso_only({}, {0, 1, 0});
  EXPECT_EQ(iso_only.split(555), (Counts{0, 555, 0, 0, 0}));
  const Emitter unnormalised({}, {2, 1, 1});
  EXPECT_EQ(unnormalised.split(8), (Counts{4, 2, 2, 0, 0}));
}

TEST(Emitter, ValidationNamesTheField) {
  EXPECT_THAT(error_of({}, {-1, 1, 1}), HasSubstr("mix.mutation"));
  EXPECT_THAT(error_of({}, {1, -0.5, 1}), HasSubstr("mix.isoline"));
  EXPECT_THAT(error_of({}, {1, 1, std::nan("")}), HasSubstr("mix.crossover"));
  EXPECT_THAT(error_of({}, {0, 0, 0}), HasSubstr("mix.mutation"));
  VariationParams p;
  p.eta = -1;
  EXPECT_THAT(error_of(p, {}), HasSubstr("eta"));
  p = {};
  p.iso_sigma = -0.1;
  EXPECT_THAT(error_of(p, {}), HasSubstr("iso_sigma"));
  p = {};
  p.line_sigma = -0.1;
  EXPECT_THAT(error_of(p, {}), HasSubstr("line_sigma"));
  p = {};
  p.mutation_rate = 1.5;
  EXPECT_THAT(error_of(p, {}), HasSubstr("mutation_rate"));
  p = {};
  p.gene_high = p.gene_low;
  EXPECT_THAT(error_of(p, {}), HasSubstr("gene_high"));
  p = {};
  p.gene_low = -INFINITY;
  EXPECT_THAT(error_of(p, {}), HasSubstr("gene_low"));
}

TEST(Emitter, CrossoverOnOneAgentTeamIsAnError) {
  const Emitter e({}, default_proportions(Method::kMixMe));
  try {
    e.check_layout(TeamLayout({10}));
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("mix.crossover"));
  }
  EXPECT_NO_THROW(e.check_layout(TeamLayout({5, 5})));
  auto archive = make_archive(TeamLayout({10}), 10, 3);
  TeamBatch out;
  std::vector<Operator> ops;
  EXPECT_THROW(e.ask(*archive, 0, 1, 6, &out, &ops), InputError);
  const Emitter single({}, default_proportions(Method::kSingle));
  EXPECT_NO_THROW(single.ask(*archive, 0, 1, 6, &out, &ops));
}

TEST(Method, NamesParseAndDefaults) {
  EXPECT_EQ(method_names(), (std::vector<std::string>{"single", "naive", "mixme", "pga-single",
                                                      "pga-naive", "pga-mixme"}));
  EXPECT_EQ(paper_method_names(), (std::vector<std::string>{"single", "naive", "mixme"}));
  for (const auto& name : method_names()) EXPECT_EQ(method_name(parse_method(name)), name);
  EXPECT_THAT(test_support::error_of([&] { parse_method("mix-me"); }),
              HasSubstr("single, naive, mixme, pga-single, pga-naive, pga-mixme"));
  const auto naive = default_proportions(Method::kNaive);
  EXPECT_DOUBLE_EQ(naive.share[0], 0.5);  // mutation
  EXPECT_DOUBLE_EQ(naive.share[2], 0.0);  // crossover
  const auto single = default_proportions(Method::kSingle);
  EXPECT_DOUBLE_EQ(single.share[1], 0.5);  // isoline
  EXPECT_DOUBLE_EQ(default_proportions(Method::kMixMe).share[2], 1.0 / 3.0);
  for (const auto method : {Method::kSingle, Method::kNaive, Method::kMixMe}) {
    for (std::size_t k = 3; k < kNumOperators; ++k) {
      EXPECT_EQ(default_proportions(method).share[k], 0.0) << operator_name(k);
    }
  }
  // The PGA-ME presets: half the batch to pg, the rest the GA of single / naive / mixme.
  const Operator pg = parse_operator("pg");
  EXPECT_TRUE(single_agent(Method::kPgaSingle));
  EXPECT_FALSE(single_agent(Method::kPgaNaive));
  for (const auto method : {Method::kPgaSingle, Method::kPgaNaive, Method::kPgaMixMe}) {
    const auto p = default_proportions(method);
    EXPECT_DOUBLE_EQ(p.share[pg], 0.5);
    double ga = 0.0;
    for (std::size_t k = 0; k < 3; ++k) ga += p.share[k];
    EXPECT_NEAR(ga, 0.5, 1e-12);
  }
  EXPECT_DOUBLE_EQ(default_proportions(Method::kPgaSingle).share[1], 0.5);
  EXPECT_DOUBLE_EQ(default_proportions(Method::kPgaNaive).share[0], 0.25);
  EXPECT_DOUBLE_EQ(default_proportions(Method::kPgaMixMe).share[2], 1.0 / 6.0);
}

TEST(Emitter, OffspringAreDeterministicInSeedIterationAndArchive) {
  const TeamLayout layout({6, 4, 5});
  auto a = make_archive(layout, 40, 25);
  auto b = make_archive(layout, 40, 25);
  const Emitter e({}, default_proportions(Method::kMixMe));
  TeamBatch out_a, out_b;
  std::vector<Operator> ops_a, ops_b;
  // Different history and a stale output buffer must not matter.
  e.ask(*b, 9, 3, 17, &out_b, &ops_b);
  e.ask(*b, 2, 1, 30, &out_b, &ops_b);
  e.ask(*a, 9, 5, 30, &out_a, &ops_a);
  e.ask(*b, 9, 5, 30, &out_b, &ops_b);
  ASSERT_EQ(out_a.size(), 30u);
  EXPECT_EQ(
      0, std::memcmp(out_a.data().data(), out_b.data().data(), out_a.data().size() * sizeof(Gene)));
  EXPECT_EQ(ops_a, ops_b);
  // Another iteration or seed gives other offspring.
  e.ask(*b, 9, 6, 30, &out_b, &ops_b);
  EXPECT_NE(out_a.data(), out_b.data());
  e.ask(*b, 10, 5, 30, &out_b, &ops_b);
  EXPECT_NE(out_a.data(), out_b.data());
}

TEST(Emitter, OffspringOfAnOperatorDoNotDependOnBatchSizeBeyondTheirSlot) {
  // Mutation-only: slot b of a batch of 10 equals slot b of a batch of 50.
  const TeamLayout layout({8});
  auto archive = make_archive(layout, 20, 20);
  const Emitter e({}, {1, 0, 0});
  TeamBatch small, large;
  std::vector<Operator> ops;
  e.ask(*archive, 4, 2, 10, &small, &ops);
  e.ask(*archive, 4, 2, 50, &large, &ops);
  EXPECT_EQ(
      0, std::memcmp(small.data().data(), large.data().data(), small.data().size() * sizeof(Gene)));
}

TEST(Emitter, SlotsFollowOperatorOrderAndEachOperatorDoesItsJob) {
  const TeamLayout layout({50, 50});
  auto archive = make_archive(layout, 100, 60);
  VariationParams params;
  params.mutation_rate = 0.1;
  const Emitter e(params, default_proportions(Method::kMixMe));
  TeamBatch out;
  std::vector<Operator> ops;
  e.ask(*archive, 1, 1, 30, &out, &ops);
  auto elite_index = [&](const Gene* genes) -> int {  // elite whose team equals genes, or -1
    for (CellIndex c : archive->filled_cells()) {
      if (std::equal(genes, genes + layout.total(), archive->team(c))) return int(c);
    }
    return -1;
  };
  auto agent_from_some_elite = [&](const Gene* child, std::size_t agent) {
    const std::size_t off = layout.agent_offset(agent), len = layout.agent_size(agent);
    for (CellIndex c : archive->filled_cells()) {
      if (std::equal(child + off, child + off + len, archive->team(c) + off)) return true;
    }
    return false;
  };
  std::size_t distinct_sources = 0;
  for (std::size_t b = 0; b < 30; ++b) {
    const Operator expected = b < 10   ? parse_operator("mutation")
                              : b < 20 ? parse_operator("isoline")
                                       : parse_operator("crossover");
    ASSERT_EQ(ops[b], expected) << b;
    const Gene* child = out.team(b);
    if (expected == parse_operator("mutation")) {
      // Close to one elite: about 10% of its genes differ, in both agents' blocks.
      std::size_t best_diff = layout.total();
      for (CellIndex c : archive->filled_cells()) {
        std::size_t diff = 0;
        for (std::size_t g = 0; g < layout.total(); ++g) diff += child[g] != archive->team(c)[g];
        best_diff = std::min(best_diff, diff);
      }
      EXPECT_GT(best_diff, 0u);
      EXPECT_LT(best_diff, 30u);
    } else if (expected == parse_operator("isoline")) {
      EXPECT_EQ(elite_index(child), -1);
    } else {
      EXPECT_TRUE(agent_from_some_elite(child, 0));
      EXPECT_TRUE(agent_from_some_elite(child, 1));
      distinct_sources += elite_index(child) == -1;  // agents from two different elites
    }
  }
  EXPECT_GT(distinct_sources, 5u);
}

TEST(Emitter, EmptyArchiveIsALogicError) {
  auto archive = make_archive(TeamLayout({3}), 5, 0);
  const Emitter e({}, {1, 1, 0});
  TeamBatch out;
  std::vector<Operator> ops;
  EXPECT_THROW(e.ask(*archive, 0, 1, 4, &out, &ops), std::logic_error);
}

TEST(OperatorName, Names) {
  EXPECT_STREQ(operator_name(0), "mutation");
  EXPECT_STREQ(operator_name(1), "isoline");
  EXPECT_STREQ(operator_name(2), "crossover");
  EXPECT_STREQ(operator_name(3), "gaussian");
  EXPECT_STREQ(operator_name(4), "sbx");
}

}  // namespace
}  // namespace mixme
