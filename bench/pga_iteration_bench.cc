// Cost of one PGA-ME iteration against one Mix-ME iteration of the same robot and batch, on
// one thread (the study's "a PGA unit may cost at most 3x a Mix-ME unit"). For each robot
// and method it runs the initial batch, then times `iterations` iterations of
// MapElites::step split into its phases: ask (variation; for pga-* the policy-gradient
// offspring), evaluate (the rollouts, recording transitions for pga-*) and tell (archive
// insertion; for pga-* the replay buffer and the critic's training). It prints CPU seconds
// (core-seconds) per iteration per phase, the ratio of each method's iteration to mixme's and
// the learning overhead (ask + tell beyond mixme's), which does not depend on how long the
// episodes are.
//
//   mixme_bench_pga_iteration [--robots hopper,halfcheetah] [--methods mixme,pga-mixme,...]
//       [--iterations 3] [--set key=value ...]
// Every unit uses the config defaults < --set < threads 1. MIXME_BENCH_SMOKE=1 (the test
// suite's smoke run, which also passes --benchmark_* flags, ignored) makes it tiny.

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"

namespace {

// CPU seconds of this thread (every unit runs on the calling thread: threads 1), so the
// numbers are core-seconds whatever else loads the machine.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

struct Phases {
  double ask = 0, evaluate = 0, tell = 0;
  double total() const { return ask + evaluate + tell; }
};

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = std::getenv("MIXME_BENCH_SMOKE") != nullptr;
  std::vector<std::string> robots = {"hopper", "halfcheetah"};
  std::vector<std::string> methods = {"mixme", "pga-mixme", "pga-naive", "pga-single"};
  int iterations = smoke ? 1 : 3;
  std::vector<std::string> sets;
  if (smoke) {
    robots = {"hopper"};
    sets = {
        "batch_size=8",       "episode_length=20", "archive.cells=16", "archive.cvt_samples=500",
        "td3.critic_steps=2", "td3.hidden=16",     "td3.batch=16",     "pg.steps=2",
        "pg.batch=16",        "td3.buffer=1000",   "policy.hidden=[8]"};
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--robots") {
      robots = split(next());
    } else if (a == "--methods") {
      methods = split(next());
    } else if (a == "--iterations") {
      iterations = std::atoi(next().c_str());
    } else if (a == "--set") {
      sets.push_back(next());
    } else if (a.rfind("--benchmark_", 0) == 0) {
      continue;  // the smoke run's google-benchmark flags
    } else {
      std::fprintf(stderr, "unknown option %s (valid: --robots, --methods, --iterations, --set)\n",
                   a.c_str());
      return 2;
    }
  }
  if (iterations < 1) iterations = 1;
  std::printf("%-12s %-11s %9s %9s %9s %9s %8s %10s\n", "robot", "method", "ask_s", "eval_s",
              "tell_s", "iter_s", "x_mixme", "overhead_s");
  try {
    for (const std::string& robot : robots) {
      std::map<std::string, double> per_iteration, learning;
      for (const std::string& method : methods) {
        mixme::ExperimentConfig cfg;
        cfg.env = robot;
        cfg.method = method;
        for (const std::string& s : sets) mixme::apply_config_override(s, &cfg);
        cfg.threads = 1;
        mixme::validate_config(&cfg);
        mixme::Experiment exp = mixme::build_experiment(cfg);
        mixme::MapElites& me = *exp.algorithm;
        mixme::Evaluator& evaluator = exp.task->evaluator();
        me.step(evaluator);  // the initial batch (and, for pga-*, the first critic training)
        Phases p;
        mixme::Evaluations evals;
        evals.record_transitions = me.gradient_learner() != nullptr;
        for (int it = 0; it < iterations; ++it) {
          double t = cpu_now();
          const mixme::TeamBatch& batch = me.ask();
          p.ask += cpu_now() - t;
          t = cpu_now();
          evaluator.evaluate(batch, me.evaluation_key(), &evals);
          p.evaluate += cpu_now() - t;
          t = cpu_now();
          me.tell(evals);
          p.tell += cpu_now() - t;
        }
        const double n = iterations;
        per_iteration[method] = p.total() / n;
        learning[method] = (p.ask + p.tell) / n;
        const auto base = per_iteration.find("mixme");
        const bool have_base = base != per_iteration.end();
        std::printf(
            "%-12s %-11s %9.3f %9.3f %9.3f %9.3f %8s %10s\n", robot.c_str(), method.c_str(),
            p.ask / n, p.evaluate / n, p.tell / n, p.total() / n,
            have_base ? std::to_string(p.total() / n / base->second).substr(0, 5).c_str() : "-",
            have_base ? std::to_string(learning[method] - learning["mixme"]).substr(0, 6).c_str()
                      : "-");
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
