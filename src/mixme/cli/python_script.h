#pragma once
// The Python helpers of the CLI (python/mixme_plot.py, the package python/mixme_study/): where
// to find them and how to run them so their own "mixme <cmd>: message" on bad input (exit 2)
// becomes the CLI's InputError.

#include <filesystem>
#include <string>
#include <vector>

namespace mixme::cli {

// First of: $MIXME_PYTHON_DIR, <exe>/../share/mixme/python (installed),
// MIXME_SOURCE_DIR/python (build tree). Throws InputError listing the places searched.
std::filesystem::path find_python_script(const std::string& file_name);
// {interpreter, "-m", package}: runs the package python/<package>/ (found as find_python_script
// finds files), whose folder this call puts first on PYTHONPATH (inherited by the child).
std::vector<std::string> python_module_command(const std::string& interpreter,
                                               const std::string& package);
// option if set, else $MIXME_PYTHON, else /usr/bin/python3.
std::string python_interpreter(const std::string& option);
// Runs args (args[0] the interpreter), passing stdout through. Exit 2 throws InputError with
// the script's message (its "<prefix>" stripped), any other failure std::runtime_error naming
// what; warnings on stderr are passed on.
void run_python_script(const std::vector<std::string>& args, const std::string& prefix,
                       const std::string& what);

}  // namespace mixme::cli
