#include "mixme/robots/segment_partition.h"

#include <cctype>
#include <string>

#include "mixme/core/error.h"

namespace mixme {
namespace {

// A positive decimal integer of at most 6 digits, or 0 if `text` is not one.
int parse_count(const std::string& text) {
  if (text.empty() || text.size() > 6) return 0;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return 0;
  }
  return std::stoi(text);
}

}  // namespace

std::string SegmentPartition::name() const {
  return std::to_string(agents) + "x" + std::to_string(segments_per_agent);
}

SegmentPartition parse_segment_partition(const std::string& text, const std::string& robot,
                                         int min_segments, int max_segments, int max_agents) {
  const std::string rule = "partition for " + robot +
                           " must be AxS (A agents of S segments each, A*S segments in total, " +
                           std::to_string(min_segments) +
                           " <= A*S <= " + std::to_string(max_segments) +
                           ", A <= " + std::to_string(max_agents) + "; e.g. 2x2, 4x2, 8x2, 16x1)";
  const std::size_t x = text.find('x');
  SegmentPartition p;
  if (x != std::string::npos) {
    p.agents = parse_count(text.substr(0, x));
    p.segments_per_agent = parse_count(text.substr(x + 1));
  }
  if (p.agents == 0 || p.segments_per_agent == 0) {
    throw InputError(rule + ", got '" + text + "'");
  }
  const long long segments = static_cast<long long>(p.agents) * p.segments_per_agent;
  if (segments < min_segments || segments > max_segments || p.agents > max_agents) {
    throw InputError(rule + ", got '" + text + "' (" + std::to_string(p.agents) + " agents, " +
                     std::to_string(segments) + " segments)");
  }
  return p;
}

}  // namespace mixme
