#include <gtest/gtest.h>

#include <QFileInfo>
#include <QTemporaryDir>

#include <cmath>

#include "model/material_params.h"
#include "widgets/plot/phase_diagram_view.h"
#include "widgets/plot/plot_overlay.h"
#include "widgets/plot/time_series_plot.h"
#include "widgets/plot/xy_plot.h"

using namespace sma::ui;

namespace {
void fill(SampleTable& t, double from, double to, double dt) {
    const long n = std::lround((to - from) / dt);
    for (long i = 0; i <= n; ++i) {
        const double s = from + double(i) * dt;
        const double v[] = {std::sin(s), 0.1 + 0.01 * s, 60 + 20 * std::sin(0.2 * s), 80 + 50 * std::sin(0.2 * s + 1)};
        t.append(s, v);
    }
}
} // namespace

TEST(TimeSeriesPlot, DrawsAtMostTwoPointsPerPixelColumnAndFollowsTheLiveEdge) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 100, 0.001); // 100k samples
    TimeSeriesPlot p("test", "y");
    p.resize(600, 300);
    p.addSeries({"y", &t, 0, colors::blue});
    p.addBand({"±2σ", &t, 0, 1, 2.0, colors::skyBlue});
    p.setTimeWindow(30);
    p.show();
    p.refresh();
    EXPECT_GT(p.pointsDrawn(), 100);
    EXPECT_LE(p.pointsDrawn(), 3 * (2 * 600 + 4));
    EXPECT_NEAR(p.viewRange().second, 100.0, 1e-6);
    EXPECT_NEAR(p.viewRange().first, 70.0, 1e-6);
    fill(t, 100.001, 110, 0.001);
    p.refresh();
    EXPECT_NEAR(p.viewRange().second, 110.0, 1e-3);
}

TEST(TimeSeriesPlot, AFrozenViewStaysPutWhileDataStreamsAndFollowReturnsToTheEdge) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 50, 0.01);
    TimeSeriesPlot p("test", "y");
    p.resize(500, 300);
    p.addSeries({"y", &t, 0, colors::blue});
    p.show();
    p.refresh();
    p.setViewRange(10, 20);
    EXPECT_FALSE(p.following());
    fill(t, 50.01, 80, 0.01);
    p.refresh();
    EXPECT_DOUBLE_EQ(p.viewRange().first, 10);
    EXPECT_DOUBLE_EQ(p.viewRange().second, 20);
    p.setFollow(true);
    EXPECT_NEAR(p.viewRange().second, 80, 1e-6);
}

TEST(TimeSeriesPlot, CursorsSnapToSamplesAndReadOutTheDifference) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 10, 0.5);
    TimeSeriesPlot p("test", "y");
    p.resize(500, 300);
    p.addSeries({"y", &t, 0, colors::blue});
    p.show();
    p.refresh();
    p.setCursorAt(0, 2.1);
    p.setCursorAt(1, 4.9);
    EXPECT_DOUBLE_EQ(p.cursorAt(0), 2.0);
    EXPECT_DOUBLE_EQ(p.cursorAt(1), 5.0);
    EXPECT_NE(p.readout().indexOf("Δ</b> t 3.000 s"), -1) << p.readout().toStdString();
}

TEST(TimeSeriesPlot, ExportsPngAndSvgAndRoundTripsItsViewState) {
    QTemporaryDir dir;
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 20, 0.01);
    EventLog events;
    events.add(5.0, "note");
    TimeSeriesPlot p("test", "y", "right");
    p.resize(500, 300);
    p.addSeries({"y", &t, 0, colors::blue});
    p.addSeries({"T", &t, 2, colors::orange, AxisSide::Right});
    p.setEvents(&events);
    p.show();
    EXPECT_EQ(p.exportTo(dir.filePath("p.png")), QString());
    EXPECT_EQ(p.exportTo(dir.filePath("p.svg")), QString());
    EXPECT_GT(QFileInfo(dir.filePath("p.png")).size(), 1000);
    EXPECT_GT(QFileInfo(dir.filePath("p.svg")).size(), 1000);

    p.setTimeWindow(12);
    p.setAxisMode(AxisSide::Left, AxisMode::ExpandOnly);
    p.axis(AxisSide::Right).setFixed(0, 200);
    p.setViewRange(3, 9);
    const QJsonObject s = p.saveState();
    TimeSeriesPlot q("test", "y", "right");
    q.addSeries({"y", &t, 0, colors::blue});
    q.addSeries({"T", &t, 2, colors::orange, AxisSide::Right});
    q.restoreState(s);
    EXPECT_EQ(q.saveState(), s);
    EXPECT_EQ(q.timeWindow(), 12);
    EXPECT_FALSE(q.following());
}

TEST(PhaseDiagramView, ShowsWhetherTheStripsOverlapAndDrawsTheTrail) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 60, 0.01);
    PhaseDiagramView v;
    v.resize(500, 400);
    const auto sep = sma::loadParams("thesis-table-3.1");
    v.setMaterial(sep.material, 100.0); // Ms and As cross at 120 MPa: separated below
    EXPECT_FALSE(v.overlapped());
    v.setMaterial(sep.material, 300.0);
    EXPECT_TRUE(v.overlapped());
    EXPECT_NE(v.overlapText().indexOf("120"), -1) << v.overlapText().toStdString();
    const auto dsc = sma::loadParams("thesis-table-6.1");
    v.setMaterial(dsc.material, 300.0);
    EXPECT_TRUE(v.overlapped());
    v.setTrajectory(&t, 2, 3);
    v.setTrailSeconds(10);
    v.show();
    v.refresh();
    EXPECT_GT(v.pointsDrawn(), 1000);
    v.setTimeRange(0, 5); // replay range: only what lies inside it
    EXPECT_LT(v.pointsDrawn(), 700);
    QTemporaryDir dir;
    EXPECT_EQ(v.exportTo(dir.filePath("pd.png")), QString());
}

TEST(XyPlot, DrawsABoundedNumberOfPointsOfTheWindow) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 100, 0.001);
    XyPlot x("loop", "T", "sigma");
    x.addSeries({"measured", &t, 2, 3, colors::blue});
    x.show();
    x.refresh();
    EXPECT_GT(x.pointsDrawn(), XyPlot::kMaxPoints / 2);
    EXPECT_LE(x.pointsDrawn(), XyPlot::kMaxPoints + 2);
    x.setWindow(1.0);
    x.refresh();
    EXPECT_LE(x.pointsDrawn(), 1002);
}

// A long run logs an event every few seconds; the plot must make scene items only for the
// markers in view (it made a line and a label per event per plot: memory grew with the run).
TEST(TimeSeriesPlot, MakesMarkerItemsOnlyForTheEventsInView) {
    SampleTable t({"y", "sd", "T", "sigma"});
    fill(t, 0, 2000, 0.1);
    EventLog log;
    for (int i = 0; i < 400; ++i) log.add(5.0 * i, QStringLiteral("limit %1").arg(i)); // every 5 s
    TimeSeriesPlot p("test", "y");
    p.resize(600, 300);
    p.addSeries({"y", &t, 0, colors::blue});
    p.setEvents(&log);
    p.setTimeWindow(30);
    p.show();
    p.refresh();
    // [1970, 2000]: the events at 1970, 1975, ..., 1995.
    EXPECT_EQ(p.overlay()->markersShown(), 6u);
    EXPECT_LE(p.overlay()->markerItems(), 7u);
    // Everything in view: at most kMaxMarkers items, all of them shown.
    p.setTimeWindow(0);
    p.refresh();
    EXPECT_EQ(p.overlay()->markerItems(), PlotOverlay::kMaxMarkers);
    EXPECT_EQ(p.overlay()->markersShown(), PlotOverlay::kMaxMarkers);
    // Back to 30 s: the pool is reused, only the ones in view are visible.
    p.setTimeWindow(30);
    p.refresh();
    EXPECT_EQ(p.overlay()->markersShown(), 6u);
    EXPECT_EQ(p.overlay()->markerItems(), PlotOverlay::kMaxMarkers);
}
