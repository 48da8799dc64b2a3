// Run-time parameters of core/search: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "search_".
#pragma once

#define KESTREL_SEARCH_PARAMS(X)
