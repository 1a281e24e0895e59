#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "widgets/plot/min_max_decimator.h"

using sma::ui::SampleTable;
using sma::ui::decimateMinMax;

namespace {
SampleTable noisyTable(std::size_t n, double dt, unsigned seed) {
    SampleTable t({"y"});
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double v = std::sin(i * dt * 0.7) + 0.2 * noise(rng);
        const double y[] = {v};
        t.append(double(i) * dt, y);
    }
    return t;
}

struct Extremes {
    float mn = INFINITY, mx = -INFINITY;
};
Extremes bruteForce(const SampleTable& t, double t0, double t1) {
    Extremes e;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t.time(i) >= t0 && t.time(i) <= t1) {
            e.mn = std::min(e.mn, t.value(i, 0));
            e.mx = std::max(e.mx, t.value(i, 0));
        }
    return e;
}
} // namespace

TEST(MinMaxDecimation, KeepsGlobalExtremesAndSingleSampleSpikes) {
    SampleTable t({"y"});
    for (int i = 0; i < 100000; ++i) {
        double v = std::sin(i * 1e-3);
        if (i == 31337) v = 25.0;   // one-sample spike up
        if (i == 77777) v = -30.0;  // and down
        const double y[] = {v};
        t.append(i * 1e-3, y);
    }
    const auto pts = decimateMinMax(t, 0, 0.0, 100.0, 400);
    ASSERT_FALSE(pts.empty());
    EXPECT_LE(pts.size(), 2 * 400 + 2);
    double mx = -INFINITY, mn = INFINITY;
    for (const auto& p : pts) {
        mx = std::max(mx, p.y());
        mn = std::min(mn, p.y());
    }
    EXPECT_EQ(mx, 25.0);
    EXPECT_EQ(mn, -30.0);
}

TEST(MinMaxDecimation, EveryPixelColumnKeepsItsMinAndMax) {
    // Both paths: raw scanning (few rows per column) and group summaries (many rows per column).
    for (std::size_t n : {20000u, 2000000u}) {
        const SampleTable t = noisyTable(n, 1e-3, 7);
        const double t0 = 0.0, t1 = t.lastTime();
        const int px = 200;
        const auto pts = decimateMinMax(t, 0, t0, t1, px);
        EXPECT_LE(pts.size(), 2 * px + 2) << n;
        for (int p = 0; p < px; p += 17) {
            // Rows of column p: times in [t0 + span p / px, t0 + span (p + 1) / px).
            const double a = t0 + (t1 - t0) * p / px, b = t0 + (t1 - t0) * (p + 1) / px;
            const Extremes e = bruteForce(t, a, std::nextafter(b, -INFINITY));
            bool haveMin = false, haveMax = false;
            for (const auto& q : pts) {
                if (q.y() == double(e.mn)) haveMin = true;
                if (q.y() == double(e.mx)) haveMax = true;
            }
            EXPECT_TRUE(haveMin) << "n " << n << " column " << p << " min " << e.mn;
            EXPECT_TRUE(haveMax) << "n " << n << " column " << p << " max " << e.mx;
        }
        for (qsizetype i = 1; i < pts.size(); ++i) EXPECT_LE(pts[i - 1].x(), pts[i].x());
    }
}

TEST(MinMaxDecimation, FewSamplesPassThroughUnchangedWithNeighboursOutsideTheRange) {
    const SampleTable t = noisyTable(1000, 0.01, 3);
    const auto pts = decimateMinMax(t, 0, 2.0, 3.0, 500);
    // 101 samples in [2, 3] plus the one before and the one after.
    ASSERT_EQ(pts.size(), 103);
    EXPECT_NEAR(pts.front().x(), 1.99, 1e-9);
    EXPECT_NEAR(pts.back().x(), 3.01, 1e-9);
    for (qsizetype i = 0; i < pts.size(); ++i) EXPECT_EQ(float(pts[i].y()), t.value(199 + std::size_t(i), 0));
}

TEST(MinMaxDecimation, SkipsNaNSamples) {
    SampleTable t({"y"});
    for (int i = 0; i < 50; ++i) {
        const double y[] = {i % 2 ? NAN : double(i)};
        t.append(i, y);
    }
    const auto pts = decimateMinMax(t, 0, 0, 49, 100);
    EXPECT_EQ(pts.size(), 25);
    for (const auto& p : pts) EXPECT_FALSE(std::isnan(p.y()));
}

TEST(MinMaxDecimation, ALongRunOfMissingSamplesBreaksTheLineOnce) {
    // R is unknown at 0 V: the line must stop there, not draw a straight segment across.
    SampleTable t({"y"});
    for (int i = 0; i < 3000; ++i) {
        const double y[] = {i >= 1000 && i < 2000 ? NAN : double(i % 7)};
        t.append(i * 0.01, y);
    }
    for (int px : {100, 5000}) { // decimated and every sample
        const auto pts = decimateMinMax(t, 0, 0.0, 29.99, px);
        int gaps = 0;
        for (const auto& p : pts) gaps += std::isnan(p.y()) ? 1 : 0;
        EXPECT_EQ(gaps, 1) << px << " pixel columns";
        EXPECT_FALSE(std::isnan(pts.front().y()));
        EXPECT_FALSE(std::isnan(pts.back().y()));
    }
}
