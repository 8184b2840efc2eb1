#pragma once
// The partition of a many-agent robot names its body: "AxS" = A agents of S consecutive
// segments each, so the robot has A*S segments (MaMuJoCo's agent_conf for ManyAgent Swimmer
// and ManyAgent Ant, e.g. "10x2", "2x3").

#include <string>

namespace mixme {

struct SegmentPartition {
  int agents = 0;
  int segments_per_agent = 0;
  int segments() const { return agents * segments_per_agent; }
  std::string name() const;  // "AxS"
};

// Parses "AxS" (positive integers, no spaces). Throws InputError naming `robot`, the rule
// (segments in [min_segments, max_segments], at most max_agents agents) and examples if the
// text is malformed or out of range.
SegmentPartition parse_segment_partition(const std::string& text, const std::string& robot,
                                         int min_segments, int max_segments, int max_agents);

}  // namespace mixme
