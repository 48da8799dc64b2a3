#include "platform_linux/common/params_file.hpp"

#include <fstream>
#include <sstream>

namespace kestrel::platform {

bool load_params_file(const std::string& path, Params& params, std::string& error) {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
        error = path + ": cannot open";
        return false;
    }
    std::ostringstream text;
    text << file.rdbuf();
    const std::string content = text.str();
    ParamParseError parse_error;
    if (parse_params(content.data(), content.size(), params, parse_error) != Status::kOk) {
        error = path + ":" + std::to_string(parse_error.line) + ": " + parse_error.reason + " (" +
                parse_error.name + ")";
        return false;
    }
    return true;
}

const char* board_params_path() { return KESTREL_BOARD_PARAMS; }

}  // namespace kestrel::platform
