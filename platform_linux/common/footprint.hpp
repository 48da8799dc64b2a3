// The memory footprint of the board's fixed-capacity structures, as printed by the tools.
#pragma once

#include <cstddef>
#include <ostream>

namespace kestrel::platform {

void print_board_footprint(std::ostream& out);

}  // namespace kestrel::platform
