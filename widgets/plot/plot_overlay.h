#pragma once
// What a time plot draws on top of its series: the A/B cursors, the hover line, the event
// markers (vertical lines with their note) and the readout box. Items live in the chart
// view's scene and are placed from the plot area and the visible time range each frame.
// Marker items exist only for the markers in view, at most kMaxMarkers (the newest): a long
// run adds an event every few seconds (the rig's limit notes), and one item pair per event
// per plot grew the scene - memory and every frame's work - for the whole run.
#include <QLabel>
#include <QRectF>
#include <QString>

#include <array>
#include <cmath>
#include <vector>

#include "widgets/plot/event_log.h"

class QChartView;
class QGraphicsLineItem;
class QGraphicsSimpleTextItem;

namespace sma::ui {

class PlotOverlay {
public:
    static constexpr std::size_t kMaxMarkers = 100; // drawn per plot; denser is unreadable anyway

    explicit PlotOverlay(QChartView* view);

    // The plot area in scene coordinates and the time range it shows.
    void layout(const QRectF& plotScene, double t0, double t1);
    void setCursor(int which, double t_s); // which 0 = A, 1 = B; NaN removes it
    double cursor(int which) const { return cursors_[std::size_t(which & 1)]; }
    void setHover(double t_s);             // NaN hides the hover line
    double hover() const { return hover_; }
    void setMarkers(const std::vector<EventMarker>& events); // call when the events changed
    std::size_t markerItems() const { return markerLines_.size(); } // scene items made for markers
    std::size_t markersShown() const;
    void setReadout(const QString& html);
    QString readoutText() const { return readout_->text(); }
    void setDark(bool dark);

private:
    void place();
    void showMarker(std::size_t item, std::size_t marker);
    double xOf(double t) const { return area_.left() + (t - t0_) / (t1_ - t0_) * area_.width(); }
    bool visible(double t) const { return std::isfinite(t) && t >= t0_ && t <= t1_ && t1_ > t0_; }

    QChartView* view_;
    QRectF area_;
    double t0_ = 0, t1_ = 1;
    std::array<double, 2> cursors_{NAN, NAN};
    double hover_ = NAN;
    std::array<QGraphicsLineItem*, 2> cursorLines_{};
    QGraphicsLineItem* hoverLine_ = nullptr;
    std::vector<EventMarker> markers_;
    std::vector<QGraphicsLineItem*> markerLines_;
    std::vector<QGraphicsSimpleTextItem*> markerLabels_;
    std::vector<std::size_t> shown_; // per item: the index in markers_ it shows (npos: none)
    QLabel* readout_;
    bool dark_ = false;
};

} // namespace sma::ui
