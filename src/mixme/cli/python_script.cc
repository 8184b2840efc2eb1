#include "mixme/cli/python_script.h"

#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/core/process.h"

namespace mixme::cli {

namespace fs = std::filesystem;

fs::path find_python_script(const std::string& file_name) {
  std::vector<fs::path> places;
  if (const char* dir = std::getenv("MIXME_PYTHON_DIR")) places.emplace_back(dir);
  const fs::path exe_dir = executable_path().parent_path();
  if (!exe_dir.empty()) places.push_back(exe_dir / ".." / "share" / "mixme" / "python");
#ifdef MIXME_SOURCE_DIR
  places.push_back(fs::path(MIXME_SOURCE_DIR) / "python");
#endif
  std::string searched;
  for (const fs::path& dir : places) {
    const fs::path script = dir / file_name;
    if (fs::is_regular_file(script)) return fs::weakly_canonical(script);
    searched += "\n  " + script.string();
  }
  throw InputError(file_name + " not found; searched:" + searched +
                   "\n(set MIXME_PYTHON_DIR to the folder holding it)");
}

std::vector<std::string> python_module_command(const std::string& interpreter,
                                               const std::string& package) {
  const fs::path dir = find_python_script(package + "/__main__.py").parent_path().parent_path();
  const char* old = std::getenv("PYTHONPATH");
  std::string path = dir.string();
  if (old != nullptr && *old != '\0') path.append(":").append(old);
  setenv("PYTHONPATH", path.c_str(), 1);
  return {interpreter, "-m", package};
}

std::string python_interpreter(const std::string& option) {
  if (!option.empty()) return option;
  const char* env = std::getenv("MIXME_PYTHON");
  return env ? env : "/usr/bin/python3";
}

void run_python_script(const std::vector<std::string>& args, const std::string& prefix,
                       const std::string& what) {
  ProcessResult run;
  try {
    run = run_process(args, /*capture_stderr=*/true);
  } catch (const SpawnError& e) {
    throw InputError(std::string(e.what()) +
                     " (set --python or MIXME_PYTHON to a python3 with matplotlib, pandas, "
                     "h5py, numpy and yaml)");
  }
  const int status = run.status;
  std::string& err = run.err;
  while (!err.empty() && err.back() == '\n') err.pop_back();
  if (err.rfind(prefix, 0) == 0) err.erase(0, prefix.size());
  if (status == 2) throw InputError(err);  // the script's own message about bad input
  if (status != 0) {
    throw std::runtime_error(what + " failed (exit " + std::to_string(status) + "): " + err);
  }
  if (!err.empty()) std::cerr << err << '\n';  // warnings
}

}  // namespace mixme::cli
