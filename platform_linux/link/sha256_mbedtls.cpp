#include "platform_linux/link/sha256_mbedtls.hpp"

#include <mbedtls/sha256.h>
#include <mbedtls/version.h>

#include <stdexcept>

namespace kestrel::platform {

struct MbedtlsSha256::Context {
    mbedtls_sha256_context sha;
};

namespace {
void check(int rc, const char* what) {
    if (rc != 0) throw std::runtime_error(what);
}
}  // namespace

MbedtlsSha256::MbedtlsSha256() : context_(std::make_unique<Context>()) {
    mbedtls_sha256_init(&context_->sha);
}

MbedtlsSha256::~MbedtlsSha256() { mbedtls_sha256_free(&context_->sha); }

// mbedTLS 2.x names the checked functions *_ret; 3.x dropped the suffix.
void MbedtlsSha256::start() {
#if MBEDTLS_VERSION_MAJOR >= 3
    check(mbedtls_sha256_starts(&context_->sha, 0), "mbedtls_sha256_starts");
#else
    check(mbedtls_sha256_starts_ret(&context_->sha, 0), "mbedtls_sha256_starts");
#endif
}

void MbedtlsSha256::update(const std::uint8_t* data, std::size_t length) {
#if MBEDTLS_VERSION_MAJOR >= 3
    check(mbedtls_sha256_update(&context_->sha, data, length), "mbedtls_sha256_update");
#else
    check(mbedtls_sha256_update_ret(&context_->sha, data, length), "mbedtls_sha256_update");
#endif
}

void MbedtlsSha256::finish(Digest& digest) {
#if MBEDTLS_VERSION_MAJOR >= 3
    check(mbedtls_sha256_finish(&context_->sha, digest.data()), "mbedtls_sha256_finish");
#else
    check(mbedtls_sha256_finish_ret(&context_->sha, digest.data()), "mbedtls_sha256_finish");
#endif
}

}  // namespace kestrel::platform
