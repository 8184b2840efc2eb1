#pragma once
// Facts about the build, recorded beside results so a number can be traced to its code.

namespace mixme {

// The git commit the binary was built from: "<sha>", "<sha>-dirty" (tracked files changed),
// or "unknown" (built outside git). Refreshed at every build (cmake/GitCommit.cmake).
const char* build_commit();

}  // namespace mixme
