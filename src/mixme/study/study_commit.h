#pragma once
// `mixme study run --commit`: each recorded unit committed to the git repository holding its
// results folder, as it is recorded (StudyOptions::on_recorded).

#include <string>

namespace mixme {

// Commits the files of the unit folder `dir` (results/<plan>/<robot>/<method>/<seed>) and the
// plan's copy three levels above it (results/<plan>/plan.yaml, when present) with the message
// "results: <plan_name> <unit_id>", and only those files. Side-by-side processes may commit at
// the same moment, so a failed `git add` or `git commit` is retried (20 attempts, 250 ms
// apart). Returns false when every attempt failed; the unit stays recorded on disk.
bool commit_study_unit(const std::string& plan_name, const std::string& unit_id,
                       const std::string& dir);

}  // namespace mixme
