#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "widgets/plot/sample_table.h"

using sma::ui::SampleTable;

using sma::ui::Retention;

namespace {
// A slow sine with two spikes far back in the history (one up in column 0, one down in 1).
double sampleAt(std::size_t i, int col) {
    const double base = std::sin(double(i) * 0.001) * (col == 0 ? 10.0 : -5.0);
    if (col == 0 && i == 1234) return 99.0;
    if (col == 1 && i == 70001) return -77.0;
    return base;
}

void fill(SampleTable& t, std::size_t n, double dt) {
    for (std::size_t i = 0; i < n; ++i) {
        const double v[] = {sampleAt(i, 0), sampleAt(i, 1)};
        t.append(double(i) * dt, v);
    }
}

Retention small() {
    Retention r;
    r.fullSpan_s = 1000.0;                           // 10 000 rows at dt 0.1
    r.maxFullRows = 4 * SampleTable::kChunkRows;
    r.historyRows = 4 * SampleTable::kChunkRows;
    r.firstBucketRows = 2; // fills the history after four folded chunks: many merges below
    return r;
}
} // namespace

TEST(SampleTable, KeepsAFixedNumberOfRowsAfterFarMoreAppendsThanTheCap) {
    SampleTable t({"a", "b"}, small());
    const std::size_t cap = small().maxFullRows + small().historyRows;
    const std::size_t n = 40 * SampleTable::kChunkRows; // 655 360 rows, 8 x the cap
    std::size_t maxSize = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double v[] = {sampleAt(i, 0), sampleAt(i, 1)};
        t.append(double(i) * 0.1, v);
        maxSize = std::max(maxSize, t.size());
    }
    EXPECT_LE(maxSize, cap);
    EXPECT_GT(t.historyRows(), 0u);
    EXPECT_GT(t.bucketRows(), small().firstBucketRows); // the history was merged
    EXPECT_EQ(t.appendedRows(), n);
    // The whole session is still there: from the first sample to the last, times in order.
    EXPECT_EQ(t.firstTime(), 0.0);
    EXPECT_EQ(t.lastTime(), double(n - 1) * 0.1);
    for (std::size_t i = 1; i < t.size(); ++i) ASSERT_LE(t.time(i - 1), t.time(i)) << i;
}

TEST(SampleTable, DecimatedHistoryKeepsTheRawExtremes) {
    SampleTable t({"a", "b"}, small());
    const std::size_t n = 40 * SampleTable::kChunkRows;
    fill(t, n, 0.1);
    ASSERT_GT(t.historyRows(), 0u);
    // Over the whole table and over the history alone, min and max equal the raw ones.
    for (int col : {0, 1}) {
        float rawMin = INFINITY, rawMax = -INFINITY, histRawMin = INFINITY, histRawMax = -INFINITY;
        const double historyEnd = t.time(t.historyRows() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            const float v = float(sampleAt(i, col));
            rawMin = std::min(rawMin, v);
            rawMax = std::max(rawMax, v);
            if (double(i) * 0.1 <= historyEnd) {
                histRawMin = std::min(histRawMin, v);
                histRawMax = std::max(histRawMax, v);
            }
        }
        float mn, mx;
        t.minMax(col, 0, t.size(), mn, mx);
        EXPECT_EQ(mn, rawMin) << col;
        EXPECT_EQ(mx, rawMax) << col;
        t.minMax(col, 0, t.historyRows(), mn, mx);
        EXPECT_EQ(mn, histRawMin) << col;
        EXPECT_EQ(mx, histRawMax) << col;
    }
    // The spikes are rows of the history, near their own time (within one bucket).
    float mn, mx;
    const std::size_t near = t.nearest(123.4);
    t.minMax(0, near > 2 ? near - 2 : 0, near + 3, mn, mx);
    EXPECT_EQ(mx, 99.0f);
    const std::size_t near2 = t.nearest(7000.1);
    t.minMax(1, near2 > 2 ? near2 - 2 : 0, near2 + 3, mn, mx);
    EXPECT_EQ(mn, -77.0f);
}

TEST(SampleTable, TheNewestSpanIsEveryRawSampleUnchanged) {
    SampleTable t({"a", "b"}); // the live views' retention: 20 minutes at full resolution
    const double dt = 0.01;   // 100 Hz
    const std::size_t n = 3 * 3600 * 100; // three hours
    fill(t, n, dt);
    ASSERT_GT(t.historyRows(), 0u);
    const double tEnd = double(n - 1) * dt;
    const std::size_t first = t.lowerBound(tEnd - t.retention().fullSpan_s);
    EXPECT_GE(first, t.historyRows());
    std::size_t raw0 = n; // the first raw sample inside the span
    while (raw0 > 0 && double(raw0 - 1) * dt >= tEnd - t.retention().fullSpan_s) --raw0;
    ASSERT_EQ(t.size() - first, n - raw0);
    for (std::size_t k = first; k < t.size(); ++k) {
        const std::size_t raw = raw0 + (k - first);
        ASSERT_EQ(t.time(k), double(raw) * dt) << k;
        ASSERT_EQ(t.value(k, 0), float(sampleAt(raw, 0))) << k;
        ASSERT_EQ(t.value(k, 1), float(sampleAt(raw, 1))) << k;
    }
    // Three hours in far fewer rows than samples.
    EXPECT_LT(t.size(), n / 4);
}

TEST(SampleTable, KeepAllKeepsEveryRow) {
    SampleTable t({"a", "b"}, Retention::keepAll());
    const std::size_t n = 10 * SampleTable::kChunkRows + 5;
    fill(t, n, 1.0);
    EXPECT_EQ(t.size(), n);
    EXPECT_EQ(t.historyRows(), 0u);
    EXPECT_EQ(t.value(1234, 0), 99.0f);
}

TEST(SampleTable, SetRetentionClearsAndAppliesTheNewBound) {
    SampleTable t({"a", "b"}, small());
    fill(t, 20 * SampleTable::kChunkRows, 0.1);
    ASSERT_GT(t.historyRows(), 0u);
    t.setRetention(Retention::keepAll()); // replay: every row of the recording
    EXPECT_TRUE(t.empty());
    const std::size_t n = 20 * SampleTable::kChunkRows;
    fill(t, n, 0.1);
    EXPECT_EQ(t.size(), n);
    EXPECT_EQ(t.historyRows(), 0u);
    t.setRetention(small());
    fill(t, n, 0.1);
    EXPECT_LT(t.size(), n);
}

TEST(SampleTable, ClearStartsAfresh) {
    SampleTable t({"a", "b"}, small());
    fill(t, 20 * SampleTable::kChunkRows, 0.1);
    const auto v = t.version();
    t.clear();
    EXPECT_TRUE(t.empty());
    EXPECT_EQ(t.historyRows(), 0u);
    EXPECT_EQ(t.bucketRows(), small().firstBucketRows);
    EXPECT_NE(t.version(), v);
    fill(t, 100, 0.1);
    EXPECT_EQ(t.size(), 100u);
    EXPECT_EQ(t.value(99, 0), float(sampleAt(99, 0)));
}

TEST(SampleTable, MinMaxOverAnyRangeMatchesAScan) {
    SampleTable t({"y"}, Retention::keepAll()); // 50 000 raw rows (times in s)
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
