#include <gtest/gtest.h>

#include <cmath>

#include "widgets/plot/sample_table.h"

using sma::ui::SampleTable;

TEST(SampleTable, DropsTheOldestChunkAtCapacityAndKeepsTheNewest) {
    SampleTable t({"a", "b"}, 4 * SampleTable::kChunkRows);
    const std::size_t n = 10 * SampleTable::kChunkRows + 5;
    for (std::size_t i = 0; i < n; ++i) {
        const double v[] = {double(i), -double(i)};
        t.append(double(i), v);
    }
    EXPECT_LE(t.size(), 4 * SampleTable::kChunkRows);
    EXPECT_EQ(t.droppedRows() + t.size(), n);
    EXPECT_EQ(t.lastTime(), double(n - 1));
    EXPECT_EQ(t.value(t.size() - 1, 1), -float(n - 1));
    EXPECT_EQ(t.time(0), double(t.droppedRows()));
}

TEST(SampleTable, MinMaxOverAnyRangeMatchesAScan) {
    SampleTable t({"y"});
    for (int i = 0; i < 50000; ++i) {
        const double v[] = {std::sin(i * 0.013) * 10 + (i == 12345 ? 99 : 0)};
        t.append(i, v);
    }
    for (auto [a, b] : {std::pair{0, 50000}, {1, 63}, {100, 20000}, {12345, 12346}, {40000, 49999}}) {
        float mn, mx;
        t.minMax(0, std::size_t(a), std::size_t(b), mn, mx);
        float emn = INFINITY, emx = -INFINITY;
        for (int i = a; i < b; ++i) {
            emn = std::min(emn, t.value(std::size_t(i), 0));
            emx = std::max(emx, t.value(std::size_t(i), 0));
        }
        EXPECT_EQ(mn, emn) << a << ".." << b;
        EXPECT_EQ(mx, emx) << a << ".." << b;
    }
}

TEST(SampleTable, LowerBoundAndNearestFindRowsByTime) {
    SampleTable t({"y"});
    for (int i = 0; i < 100; ++i) {
        const double v[] = {0};
        t.append(i * 0.5, v);
    }
    EXPECT_EQ(t.lowerBound(10.0), 20u);
    EXPECT_EQ(t.lowerBound(10.1), 21u);
    EXPECT_EQ(t.nearest(10.2), 20u);
    EXPECT_EQ(t.nearest(10.3), 21u);
    EXPECT_EQ(t.nearest(-5), 0u);
    EXPECT_EQ(t.nearest(1e9), 99u);
    EXPECT_EQ(t.columnIndex("y"), 0);
    EXPECT_EQ(t.columnIndex("z"), -1);
}
