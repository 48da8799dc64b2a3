// link::Sha256 over mbedTLS (Debian libmbedtls-dev; link mbedcrypto). One instance per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "link/mavlink_signing.hpp"

namespace kestrel::platform {

class MbedtlsSha256 final : public link::Sha256 {
  public:
    MbedtlsSha256();
    ~MbedtlsSha256() override;
    MbedtlsSha256(const MbedtlsSha256&) = delete;
    MbedtlsSha256& operator=(const MbedtlsSha256&) = delete;

    void start() override;
    void update(const std::uint8_t* data, std::size_t length) override;
    void finish(Digest& digest) override;

  private:
    struct Context;
    std::unique_ptr<Context> context_;  // keeps mbedTLS headers out of this header
};

}  // namespace kestrel::platform
