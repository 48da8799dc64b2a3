// Hardware abstraction: where the core's text messages go (a console, a file, STATUSTEXT).
#pragma once

#include <cstdint>

namespace kestrel::hal {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarning, kError };

class Log {
  public:
    // `message` is only valid during the call; implementations copy what they keep.
    virtual void write(LogLevel level, const char* message) = 0;

  protected:
    ~Log() = default;
};

}  // namespace kestrel::hal
