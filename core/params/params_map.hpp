// Run-time parameters of core/map: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "map_".
#pragma once

#define KESTREL_MAP_PARAMS(X)
