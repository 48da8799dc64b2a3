// Loads a parameter file (see core/params) and reports errors as `file:line: reason (name)`.
#pragma once

#include <string>

#include "params/params.hpp"

namespace kestrel::platform {

// On failure returns false and sets `error`; `params` is then unspecified.
bool load_params_file(const std::string& path, Params& params, std::string& error);

// The board's default parameter file, compiled in from boards/<name>/defaults.params.
const char* board_params_path();

}  // namespace kestrel::platform
