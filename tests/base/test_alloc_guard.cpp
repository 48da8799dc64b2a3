// The allocation guard must itself be proven: a guard that never fires proves nothing.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <memory>
#include <vector>

#include "alloc_guard.hpp"

namespace kestrel::test {
namespace {

// Keeps the compiler from eliding a new/delete pair.
void* volatile g_sink = nullptr;

TEST(AllocGuard, CountsOperatorNew) {
    AllocationCounter counter;
    auto* p = new int(3);
    g_sink = p;
    delete p;
    EXPECT_EQ(counter.allocations(), 1u);
}

TEST(AllocGuard, CountsArrayAndAlignedNew) {
    struct alignas(64) Wide {
        double v[8];
    };
    AllocationCounter counter;
    auto* a = new double[16];
    g_sink = a;
    delete[] a;
    auto* w = new Wide();
    g_sink = w;
    delete w;
    EXPECT_EQ(counter.allocations(), 2u);
}

TEST(AllocGuard, CountsCAllocationFunctions) {
    AllocationCounter counter;
    void* m = std::malloc(32);
    g_sink = m;
    m = std::realloc(m, 64);
    g_sink = m;
    std::free(m);
    void* c = std::calloc(4, 8);
    g_sink = c;
    std::free(c);
    void* aligned = nullptr;
    ASSERT_EQ(posix_memalign(&aligned, 64, 128), 0);
    g_sink = aligned;
    std::free(aligned);
    EXPECT_EQ(counter.allocations(), 4u);
}

TEST(AllocGuard, CountsStandardContainersAndDynamicEigen) {
    AllocationCounter counter;
    std::vector<int> v(100);
    g_sink = v.data();
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(20, 20);
    g_sink = m.data();
    EXPECT_GE(counter.allocations(), 2u);
}

// The negative test: a planted allocation inside a NoHeapScope must fail the test.
TEST(AllocGuard, NoHeapScopeFailsOnPlantedAllocation) {
    EXPECT_NONFATAL_FAILURE(
        {
            NoHeapScope scope("planted");
            auto planted = std::make_unique<int>(1);
            g_sink = planted.get();
        },
        "planted: 1 heap allocation(s)");
}

TEST(AllocGuard, NoHeapScopePassesOnFixedSizeWork) {
    NoHeapScope scope("fixed-size Eigen");
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity() * 2.0;
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Ones();
    Eigen::Matrix<double, 6, 1> x = a.llt().solve(b);
    EXPECT_DOUBLE_EQ(x(0), 0.5);
    EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace kestrel::test
