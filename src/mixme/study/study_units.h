#pragma once
// results/<plan>/units.json: a plan's expanded units as the study report reads them
// (python/mixme_study/units.py; docs/STUDY.md "Inputs"), so the report never parses a plan.
// Written by every `mixme study run`, and by `mixme study units` / `mixme study report` for
// recorded results. The same plan gives the same bytes.

#include <string>

#include "mixme/study/study_plan.h"

namespace mixme {

// The document: the plan's name, description, robots, methods, variants (names and their
// settings), seeds, `set`, `budget` and `generalisation` as written (YAML scalars kept as
// their text), the perturbations the units generalise over, the plan file's text, and per
// unit (in the plan's order, seed-major) its id, robot, method, variant, seed and the
// resolved settings the report shows.
std::string study_units_json(const StudyPlan& plan);
// Writes study_units_json(plan) to <results_dir>/units.json atomically (a temporary file per
// process, then a rename: side-by-side ranks may write it at once). Returns the path.
std::string write_study_units(const StudyPlan& plan, const std::string& results_dir);

}  // namespace mixme
