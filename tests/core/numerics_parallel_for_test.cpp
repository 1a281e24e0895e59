// numerics::parallelFor: every index exactly once, worker ids in range, and a throw from any
// call comes back to the caller (escaping a std::thread it would terminate the program).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "numerics/parallel_for.h"

using sma::numerics::parallelFor;

TEST(ParallelFor, VisitsEveryIndexOnceOnTheGivenWorkers) {
    std::vector<std::atomic<int>> seen(1000);
    std::atomic<bool> workerInRange{true};
    parallelFor(3, seen.size(), [&](std::size_t w, std::size_t i) {
        if (w >= 3) workerInRange = false;
        ++seen[i];
    });
    for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].load(), 1) << i;
    EXPECT_TRUE(workerInRange.load());
}

TEST(ParallelFor, RethrowsTheFirstExceptionAfterJoining) {
    EXPECT_THROW(parallelFor(4, 100,
                             [](std::size_t, std::size_t i) {
                                 if (i == 37) throw std::runtime_error("item 37");
                             }),
                 std::runtime_error);
    EXPECT_THROW(parallelFor(1, 5, [](std::size_t, std::size_t) { throw std::logic_error("serial"); }),
                 std::logic_error);
}
