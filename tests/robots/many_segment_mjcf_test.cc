#include "mixme/robots/many_segment_mjcf.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "../support/common_test_names.h"

namespace mixme {
namespace {

// One row per generator of many_segment_mjcf.h: a segment count, a name its text must hold at
// that count, and a count below its minimum.
struct Generator {
  const char* name;
  std::string (*mjcf)(int segments);
  int segments;
  const char* generated_name;
  int too_few;
};

const Generator kGenerators[] = {
    {"ant", many_segment_ant_mjcf, 3, "name=\"torso_2\"", 0},
    {"swimmer", many_segment_swimmer_mjcf, 7, "name=\"back\"", 1},
};

TEST(ManySegmentMjcf, GeneratedModelIsDeterministic) {
  for (const Generator& g : kGenerators) {
    EXPECT_EQ(g.mjcf(g.segments), g.mjcf(g.segments)) << g.name;
    EXPECT_THAT(g.mjcf(g.segments), HasSubstr(g.generated_name)) << g.name;
    EXPECT_THROW(g.mjcf(g.too_few), std::invalid_argument) << g.name;
  }
}

}  // namespace
}  // namespace mixme
