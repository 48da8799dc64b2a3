// Test support: makes Eigen assert (EIGEN_RUNTIME_NO_MALLOC) on any heap allocation inside the
// scope, so a test proves a numeric routine works on fixed storage only.
#pragma once

#include <Eigen/Core>

namespace kestrel::test {

class EigenNoMallocScope {
  public:
    EigenNoMallocScope() { Eigen::internal::set_is_malloc_allowed(false); }
    ~EigenNoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
    EigenNoMallocScope(const EigenNoMallocScope&) = delete;
    EigenNoMallocScope& operator=(const EigenNoMallocScope&) = delete;
};

}  // namespace kestrel::test
