// kestrel_info: what this build is. Prints the board, its capacities and memory footprint, and
// the run-time parameters after loading a parameter file (the board's defaults unless given).
#include <cstdio>
#include <iostream>
#include <string>

#include "platform_linux/common/footprint.hpp"
#include "platform_linux/common/params_file.hpp"

namespace {

void print_params(const kestrel::Params& params) {
    std::cout << "parameters:\n";
    for (std::size_t i = 0; i < kestrel::param_count(); ++i) {
        const kestrel::ParamSpec& spec = kestrel::param_spec(i);
        std::cout << "  " << spec.name << " = " << kestrel::param_value(params, i) << "   # "
                  << spec.description << "\n";
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::string params_path = kestrel::platform::board_params_path();
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--params" && i + 1 < argc) {
            params_path = argv[++i];
        } else {
            std::cerr << "usage: kestrel_info [--params FILE]\n";
            return 2;
        }
    }
    kestrel::platform::print_board_footprint(std::cout);
    kestrel::Params params;
    std::string error;
    if (!kestrel::platform::load_params_file(params_path, params, error)) {
        std::cerr << "kestrel_info: " << error << "\n";
        return 1;
    }
    std::cout << "parameter file: " << params_path << "\n";
    print_params(params);
    return 0;
}
