#pragma once
// Where MJCF models are found at run time, first hit wins:
//   $MIXME_MODELS/<file>; <exe dir>/../share/mixme/models/<file>; <exe dir>/../models/<file>
//   (build tree); MIXME_SOURCE_DIR/models/<file> (compiled-in source tree).

#include <string>

namespace mixme {

// Absolute path of models/<file>; throws InputError listing the places searched.
std::string find_model_file(const std::string& file);

}  // namespace mixme
