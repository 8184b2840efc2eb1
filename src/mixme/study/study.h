#pragma once
// Runs a study plan unit by unit and records each finished unit's small files under
// results/<plan>/<unit id>/ (docs/STUDY.md): config.yaml, metrics.csv (thinned),
// generalise_<perturbation>.csv and summary.json, the last written only when the others are
// in place. A recorded unit is never run again; an unfinished one resumes from its run folder
// (runs/<plan>/<unit id>/, checkpoints included, never recorded).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mixme/core/evaluator.h"
#include "mixme/study/study_plan.h"

namespace mixme {

class Task;

struct StudyOptions {
  std::string results_dir;    // default results/<plan name>
  std::string runs_dir;       // default runs/<plan name>
  std::string only;           // unit filter (glob over unit ids)
  std::uint64_t threads = 0;  // overrides every unit's threads when > 0
  std::size_t max_units = 0;  // stop after this many newly recorded units; 0 = no limit
  bool quiet = false;         // no training progress lines
  // Side-by-side runs (one mpirun job, each rank its own units): this process takes the
  // units at positions k of the (filtered) plan with k % shards == shard.
  int shard = 0, shards = 1;
  // Scores unit's training batches instead of the task's own evaluator (an MPI evaluator that
  // spreads the unit over several ranks); see TrainOptions::evaluator_for.
  std::function<Evaluator*(const StudyUnit& unit, Task&)> evaluator_for;
  // Called after a unit is recorded (e.g. to commit its folder).
  std::function<void(const StudyUnit&, const std::string& unit_dir)> on_recorded;
  // Status lines ("[3/75] ant/mixme/seed1: ...").
  std::function<void(const std::string&)> print;
};

enum class UnitState { kRecorded, kInProgress, kPending };
const char* unit_state_name(UnitState state);

struct StudyStatus {
  std::vector<StudyUnit> units;
  std::vector<UnitState> states;
  std::size_t recorded = 0;
};
// Which units are recorded, started (a run folder exists) or not yet started.
StudyStatus study_status(const StudyPlan& plan, const StudyOptions& options);

struct StudyResult {
  std::size_t recorded_now = 0;
  std::size_t recorded_total = 0;
  std::size_t units = 0;
  int signal = 0;  // set if a stop signal ended the study early
};
// Runs every unit not yet recorded (in plan order). A stop signal checkpoints the current
// unit and returns with signal set; the next call resumes it.
StudyResult run_study(const StudyPlan& plan, const StudyOptions& options);

// Keeps the header, the first row, the last row and evenly spaced rows between, at most
// max_rows rows in all (metrics.csv text in, text out). Rows are kept whole, unchanged.
std::string thin_metrics_csv(const std::string& csv, std::size_t max_rows);

// Process CPU time (user + system, all threads) in seconds.
double process_cpu_seconds();

}  // namespace mixme
