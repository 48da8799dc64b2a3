// Run-time parameters of core/backend: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "backend_".
#pragma once

#define KESTREL_BACKEND_PARAMS(X)
