#include "mixme/experiment/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <thread>
#include <vector>

#include "mixme/benchmarks/benchmark_tasks.h"
#include "mixme/core/error.h"
#include "mixme/core/system_memory.h"
#include "mixme/emitter/method.h"
#include "mixme/experiment/experiment.h"
#include "mixme/pga/pga_learner.h"
#include "mixme/policy/mlp_memory.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();

std::uint64_t add(std::uint64_t a, std::uint64_t b) { return saturating_add(a, b); }
std::uint64_t mul(std::uint64_t a, std::uint64_t b) { return saturating_mul(a, b); }

std::uint64_t hardware_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

}  // namespace

std::uint64_t MemoryEstimate::total() const {
  return add(add(add(add(archive, checkpoint), add(batch, centroids)), policies), gradients);
}

std::string format_bytes(std::uint64_t bytes) {
  if (bytes == kMax) return "more than 16 EiB";
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 6) {
    v /= 1024.0;
    ++u;
  }
  char buf[48];
  if (u == 0) {
    std::snprintf(buf, sizeof(buf), "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(buf, sizeof(buf), "%.1f %s", v, units[u]);
  }
  return buf;
}

std::string MemoryEstimate::breakdown() const {
  return "archive " + format_bytes(archive) + " (" + std::to_string(cells) + " cells x " +
         std::to_string(genes_per_team) + " genes) + checkpoint writing " +
         format_bytes(checkpoint) + " + batch " + format_bytes(batch) + " + CVT samples " +
         format_bytes(centroids) + " + policies " + format_bytes(policies) + " (" +
         std::to_string(threads) + " threads)" +
         (gradients > 0 ? " + replay buffer and critic " + format_bytes(gradients) : "") + " = " +
         format_bytes(total());
}

MemoryEstimate estimate_memory(const ExperimentConfig& cfg) {
  // The task as make_task builds it (partition, descriptor and sizes included), minus the
  // evaluator: one route from a config to a task.
  return estimate_memory(cfg, task_shape(cfg));
}

MemoryEstimate estimate_memory(const ExperimentConfig& cfg, const TaskShape& shape) {
  MemoryEstimate e;
  const TaskSpec& spec = shape.spec;
  const std::uint64_t agents = spec.layout.num_agents();
  e.genes_per_team = spec.layout.total();
  if (!shape.views.empty()) {
    // Saturating, from the sizes (an absurd hidden size must not wrap to a small figure).
    const std::vector<std::uint64_t> hidden(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
    e.genes_per_team = 0;
    for (const AgentView& view : shape.views) {
      e.genes_per_team = add(
          e.genes_per_team, mlp_cost(view.observation.size(), hidden, view.actuators.size()).genes);
    }
  }
  // Per evaluation thread: its team's packed MLPs and its MuJoCo data.
  const std::uint64_t policy_per_thread = shape.thread_bytes;
  // Tasks whose evaluation threads hold memory of their own (robots, the particle world).
  e.threads = policy_per_thread > 0 ? (cfg.threads > 0 ? cfg.threads : hardware_threads()) : 0;
  ExperimentConfig resolved = cfg;
  resolve_archive_defaults(spec, &resolved);
  const ArchiveConfig archive =
      resolve_archive_config(archive_config(resolved), spec.descriptor_dim);
  std::uint64_t cells = 1;
  if (archive.type == "grid") {
    for (auto bins : archive.grid_shape) cells = mul(cells, bins);
  } else {
    cells = archive.cells;
    e.centroids = mul(add(archive.cvt_samples, cells), mul(spec.descriptor_dim, sizeof(double)));
  }
  e.cells = cells;
  const std::uint64_t team_bytes = mul(e.genes_per_team, sizeof(Gene));
  const std::uint64_t per_cell =
      add(team_bytes, add(mul(spec.descriptor_dim, sizeof(double)), sizeof(double) + 1));
  e.archive = add(mul(cells, per_cell), mul(agents, 2 * sizeof(std::size_t)));
  // Writing a checkpoint: the archive's snapshot moves into HDF5's in-memory image (allocated
  // with 1/8 to spare), which is then copied once into the sealed file bytes
  // (write_checkpoint): two copies and the spare at the peak.
  e.checkpoint = mul(cells, per_cell);
  e.checkpoint = add(mul(2, e.checkpoint), e.checkpoint / 8);
  const std::uint64_t initial =
      cfg.initial_batch_size > 0 ? cfg.initial_batch_size : cfg.batch_size;
  const std::uint64_t teams = std::max(initial, cfg.batch_size);
  e.batch = mul(teams, add(team_bytes, mul(add(spec.descriptor_dim, 2), sizeof(double))));
  e.policies = mul(e.threads, policy_per_thread);
  if (uses_gradients(cfg) && !shape.transitions.empty()) {
    std::vector<std::size_t> hidden(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
    const TransitionShape& rows = shape.transitions.shape;
    // The learner, plus two copies of its full buffer while a checkpoint is written (the
    // saved bytes and the HDF5 image).
    const std::uint64_t buffer =
        ReplayBuffer::bytes_for(rows, static_cast<std::uint64_t>(cfg.variation.td3_buffer));
    e.gradients = add(pga_learner_bytes(rows, pga_agents(shape.transitions, hidden), cfg.variation),
                      mul(2, buffer));
  }
  return e;
}

std::uint64_t parse_memory_size(const std::string& text, const std::string& origin) {
  auto fail = [&]() -> std::uint64_t {
    throw InputError(origin + ": '" + text +
                     "' is not a memory size (e.g. 512M, 4G, 1.5GiB or a number of bytes)");
  };
  std::size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) {
    ++i;
  }
  const std::string number = text.substr(0, i);
  std::string unit = text.substr(i);
  unit.erase(0, unit.find_first_not_of(' '));
  if (number.empty() || std::count(number.begin(), number.end(), '.') > 1 || number == ".") {
    return fail();
  }
  std::string u;
  for (char ch : unit) u += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (u.size() >= 2 && u.substr(u.size() - 2) == "IB")
    u.erase(u.size() - 2);
  else if (!u.empty() && (u.back() == 'B' || u.back() == 'I'))
    u.pop_back();
  double scale = 1.0;
  if (u.empty())
    scale = 1.0;
  else if (u == "K")
    scale = 1024.0;
  else if (u == "M")
    scale = 1024.0 * 1024.0;
  else if (u == "G")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (u == "T")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else
    return fail();
  const double bytes = std::strtod(number.c_str(), nullptr) * scale;
  if (!std::isfinite(bytes) || bytes < 1.0 || bytes >= 1.8e19) return fail();
  return static_cast<std::uint64_t>(bytes);
}

std::uint64_t memory_limit(const ExperimentConfig& cfg, std::string* limit_source) {
  std::uint64_t limit = kMax;
  std::string source = "no limit known";
  if (auto machine = machine_memory()) {
    limit = *machine;
    source = "the machine's memory";
  }
  auto lower = [&](std::uint64_t value, const std::string& name) {
    if (value < limit) {
      limit = value;
      source = name;
    }
  };
  if (cfg.memory_limit != "auto") {
    lower(parse_memory_size(cfg.memory_limit, "config key 'memory_limit'"),
          "memory_limit = " + cfg.memory_limit);
  } else if (const char* env = std::getenv("MIXME_MEMORY_LIMIT"); env && *env) {
    lower(parse_memory_size(env, "MIXME_MEMORY_LIMIT"), std::string("MIXME_MEMORY_LIMIT=") + env);
  }
  if (limit_source) *limit_source = source;
  return limit;
}

void check_memory_budget(const ExperimentConfig& cfg) { check_memory_budget(cfg, task_shape(cfg)); }

void check_memory_budget(const ExperimentConfig& cfg, const TaskShape& shape) {
  std::string source;
  const std::uint64_t limit = memory_limit(cfg, &source);
  const MemoryEstimate e = estimate_memory(cfg, shape);
  if (e.total() <= limit) return;
  throw InputError("this run needs about " + format_bytes(e.total()) +
                   " of memory but the limit is " + format_bytes(limit) + " (" + source +
                   "): " + e.breakdown() +
                   ". Lower policy.hidden, archive.cells (or archive.grid_shape), batch_size or "
                   "threads (with mix.pg: td3.buffer), or raise memory_limit / MIXME_MEMORY_LIMIT "
                   "(docs/USAGE.md)");
}

}  // namespace mixme
