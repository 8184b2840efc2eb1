// mixme bench: rollout throughput per robot against the physics limit measured in the same
// run (rollout/throughput.h), or with --mpi (under mpirun) the MPI evaluator's throughput.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/core/error.h"
#include "mixme/particles/particle_throughput.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/throughput.h"
#ifdef MIXME_WITH_MPI
#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/mpi_throughput.h"
#endif

namespace mixme::cli {

namespace {

struct BenchArgs {
  std::string robot = "all";
  // --partition ("" = each robot's default; sizes a many-agent robot), --seconds, --rounds,
  // --threads, --episode-length, --hidden, --single-agent; robot and integrator per robot.
  ThroughputOptions measure;
  bool episode_length_given = false;
  bool mpi = false;
  bool simd = false;
  std::string integrator = "default";
  // --robot simple_spread (the particle world, particle_throughput.h)
  std::vector<std::size_t> agents = {3, 24};
  std::string actions = "continuous";
};

void run_particle_bench(const BenchArgs& args) {
  std::vector<SpreadThroughputResult> results;
  for (std::size_t n : args.agents) {
    SpreadThroughputOptions o;
    o.task.agents = n;
    o.task.actions = parse_spread_actions(args.actions);
    o.task.single_agent = args.measure.single_agent;
    o.task.hidden = args.measure.hidden;
    o.task.episode_length = args.episode_length_given ? args.measure.episode_length
                                                      : SpreadConstants::kDefaultEpisodeLength;
    o.seconds = args.measure.seconds;
    o.rounds = args.measure.rounds;
    o.threads = args.measure.threads;
    results.push_back(measure_spread_throughput(o));
    std::fprintf(stderr, "measured simple_spread N=%zu\n", n);
  }
  std::fputs(format_spread_throughput_table(results).c_str(), stdout);
}

std::vector<std::string> robots_to_measure(const std::string& robot) {
  if (robot == "all") return robot_names();
  std::vector<std::string> valid = robot_names();
  for (const std::string& name : valid) {
    if (name == robot) return {robot};
  }
  valid.push_back("all");
  fail_unknown("robot", robot, valid);
}

ThroughputOptions throughput_options(const BenchArgs& args, const std::string& robot) {
  ThroughputOptions options = args.measure;
  options.robot = robot;
  options.integrator = parse_integrator(args.integrator);
  return options;
}

void run_bench(const BenchArgs& args) {
  if (!(args.measure.seconds > 0.0)) throw InputError("--seconds must be > 0");
  if (args.measure.threads < 0) throw InputError("--threads must be >= 0 (0 = all cores)");
  if (args.measure.rounds < 1) throw InputError("--rounds must be >= 1");
  if (is_particle_task(args.robot)) {
    if (args.mpi || args.simd) throw InputError("--mpi and --simd measure robots only");
    run_particle_bench(args);
    return;
  }
  const std::vector<std::string> robots = robots_to_measure(args.robot);
  if (args.mpi) {
#ifdef MIXME_WITH_MPI
    MpiSession session;
    if (session.rank() == 0) {
      std::printf("%-12s %6s %9s %12s %12s %12s %8s %8s\n", "robot", "ranks", "thr/rank",
                  "(a) phys/s", "threads/s", "mpi/s", "scaling", "mpi/thr");
    }
    for (const std::string& robot : robots) {
      BenchArgs per_rank = args;
      if (per_rank.measure.threads == 0) per_rank.measure.threads = 1;
      const auto result = measure_mpi_throughput(throughput_options(per_rank, robot));
      if (result) {
        std::printf("%-12s %6d %9d %12.0f %12.0f %12.0f %8.3f %8.3f\n", result->robot.c_str(),
                    result->ranks, result->threads_per_rank, result->physics_steps_per_second,
                    result->threads_steps_per_second, result->mpi_steps_per_second,
                    result->scaling(), result->vs_threads());
        if (result->rank0_cpus > 0 &&
            result->rank0_cpus < result->ranks * result->threads_per_rank) {
          std::printf(
              "note: rank 0 may run on %d CPU(s) only, so threads/s and mpi/thr are not "
              "a fair comparison: run mpirun with --bind-to none\n",
              result->rank0_cpus);
        }
        std::fflush(stdout);
      }
    }
    if (session.rank() == 0) {
      std::printf(
          "(a) = rank 0's one-thread physics limit; threads/s = rank 0 alone with ranks x "
          "thr/rank threads;\nmpi/s = the MPI evaluator over every rank; scaling = mpi / (a x "
          "ranks x thr/rank); mpi/thr = mpi / threads (rounds alternate, best of each)\n");
    }
    return;
#else
    throw InputError("--mpi: this mixme was built without MPI (MIXME_WITH_MPI=OFF)");
#endif
  }
  if (args.simd) {
    std::printf("%-12s %-10s %12s\n", "robot", "target", "policy_us");
    for (const std::string& robot : robots) {
      for (const PolicyCost& cost : measure_policy_targets(throughput_options(args, robot))) {
        std::printf("%-12s %-10s %12.2f\n", robot.c_str(), cost.target.c_str(),
                    cost.seconds_per_step * 1e6);
      }
    }
    std::printf(
        "policy_us = thread CPU microseconds of one control step of the team policy "
        "(reference: the scalar MLP loops alone, std::fma)\n");
    return;
  }
  std::vector<ThroughputResult> results;
  for (const std::string& robot : robots) {
    results.push_back(measure_throughput(throughput_options(args, robot)));
    std::fprintf(stderr, "measured %s\n", robot.c_str());
  }
  std::fputs(
      format_throughput_table(results, args.measure.episode_length, args.measure.rounds).c_str(),
      stdout);
}

}  // namespace

void add_bench_options(CLI::App* cmd) {
  BenchArgs* args = bind_command(cmd, run_bench);
  cmd->add_option("--robot", args->robot,
                  "robot name or 'all' (the robots), or simple_spread (the particle world: "
                  "engine vs policy-only bound, --agents)")
      ->capture_default_str();
  cmd->add_option("--agents", args->agents,
                  "simple_spread: team sizes to measure (2..48 each, e.g. 3,24)")
      ->delimiter(',')
      ->check(whole_number(2, 48))
      ->capture_default_str();
  cmd->add_option("--actions", args->actions, "simple_spread: continuous | discrete")
      ->capture_default_str();
  add_number_option(cmd, "--seconds", &args->measure.seconds, "seconds per measurement", 0.001,
                    86400.0);
  add_whole_option(cmd, "--rounds", &args->measure.rounds,
                   "interleaved rounds per measurement; each rate is the best round", 1, 1000000);
  add_whole_option(cmd, "--threads", &args->measure.threads,
                   "threads for (c), or per rank with --mpi (0 = all cores; --mpi: 1)", 0, 4096);
  cmd->add_option("--episode-length", args->measure.episode_length,
                  "control steps per episode (simple_spread: 25 unless given)")
      ->check(whole_number(1, 10000000))
      ->each([state = args](const std::string&) { state->episode_length_given = true; })
      ->capture_default_str();
  add_whole_option(cmd, "--hidden", &args->measure.hidden,
                   "hidden layer sizes of every agent's MLP (1..4096 each)", 1, 4096);
  cmd->add_option("--partition", args->measure.partition,
                  "partition into agents (default: each robot's); for manyagent_swimmer and "
                  "manyagent_ant AxS also sizes the body, e.g. 16x1");
  cmd->add_option("--integrator", args->integrator,
                  "physics integrator, as robot.integrator: " + integrator_help())
      ->capture_default_str();
  cmd->add_flag("--single-agent", args->measure.single_agent,
                "one MLP over the full observation instead of the default partition");
  cmd->add_flag("--mpi", args->mpi,
                "run under mpirun: the MPI evaluator over all ranks vs rank 0's physics limit");
  cmd->add_flag("--simd", args->simd,
                "instead: the team policy's cost on every SIMD target this CPU runs");
}

}  // namespace mixme::cli
