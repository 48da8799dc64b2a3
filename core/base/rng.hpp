// The project's own random numbers: xoshiro256** seeded through splitmix64, with our own
// distributions. The standard library's distributions differ between implementations, so
// simulations and benchmarks would not repeat across toolchains if we used them.
#pragma once

#include <cstdint>

namespace kestrel {

class Rng {
  public:
    explicit Rng(std::uint64_t seed);

    std::uint64_t next_u64();
    // Uniform in [0, 1) with 53 random bits.
    double uniform01();
    double uniform(double lo, double hi);
    // Uniform integer in [0, n); n > 0. Unbiased (rejection sampling).
    std::uint64_t below(std::uint64_t n);
    // Standard normal by Marsaglia's polar method (needs only log and sqrt).
    double normal();
    double normal(double mean, double stddev) { return mean + stddev * normal(); }

  private:
    std::uint64_t state_[4];
    bool has_spare_ = false;
    double spare_ = 0.0;
};

}  // namespace kestrel
