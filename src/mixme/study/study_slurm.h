#pragma once
// A SLURM batch script for a study plan: one job-array task per unit not yet recorded, each
// running `mixme study run --only <unit>` under srun (docs/STUDY.md, "On a cluster").
// Resubmitting unfinished units = generating the script again (recorded units drop out) and
// submitting it; an interrupted unit resumes from its run folder.

#include <cstdint>
#include <string>
#include <vector>

namespace mixme {

struct SlurmOptions {
  std::string mixme;        // absolute path of the mixme binary the tasks run
  std::string plan;         // plan path as the tasks see it (absolute)
  std::string workdir;      // folder the tasks cd into (results/ and runs/ are relative to it)
  std::string results_dir;  // passed on as --results if set
  std::string runs_dir;     // passed on as --runs if set
  std::string logs_dir;     // one log file per task: <logs>/<job>-<array job>_<task>.out
  std::string job_name;
  int ranks_per_unit = 1;  // MPI ranks of one unit (srun --ntasks)
  int threads = 2;         // threads per rank (--cpus-per-task)
  std::string time = "04:00:00";
  std::string partition, account;
  int max_parallel = 0;  // array throttle (%M); 0 = no limit
};

// Throws InputError naming the first bad option (counts, --time, names with spaces).
void validate_slurm_options(const SlurmOptions& options);

// The script; units are the ids of the units to run (not empty). Throws InputError for bad
// options (naming them).
std::string slurm_script(const std::vector<std::string>& units, const SlurmOptions& options,
                         const std::string& generated_by);

}  // namespace mixme
