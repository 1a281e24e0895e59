#pragma once
// The stress-temperature phase diagram of a parameter set (thesis 2.4, Fig. 2.5/2.9,
// Eqs. 2.37-2.38): the four transformation lines sigma = C (T - T0) for Mf, Ms (slope CM)
// and As, Af (slope CA), the forward (A -> M) strip between Mf and Ms and the reverse
// (M -> A) strip between As and Af shaded - translucent, so where they overlap (the DSC
// case of 6.2, or above the crossing stress of Table 3.1) both show - and the estimated
// trajectory: a fading trail of the last N seconds coloured by time, the older path in
// grey, and the current point. Live it follows the newest sample; in replay it follows
// the selected time range.
#include <QChartView>

#include <cstdint>
#include <vector>

#include "model/material_params.h"
#include "widgets/plot/plot_palette.h"
#include "widgets/plot/sample_table.h"

class QAreaSeries;
class QLineSeries;
class QScatterSeries;
class QValueAxis;

namespace sma::ui {

class PhaseDiagramView : public QChartView {
    Q_OBJECT
public:
    explicit PhaseDiagramView(QWidget* parent = nullptr);

    void setMaterial(const SmaMaterial& m, double sigmaMax_MPa = 300.0);
    void setTrajectory(const SampleTable* table, int Tcolumn, int sigmaColumn);
    void setTrailSeconds(double s);
    double trailSeconds() const { return trail_s_; }
    // Live: the trail ends at the newest sample. Otherwise it ends at t1 and the history
    // starts at t0 (a replay's selected range).
    void followLive();
    void setTimeRange(double t0, double t1);
    bool overlapped() const { return overlapped_; }
    QString overlapText() const { return overlapText_; }

    void setAppearance(const PlotAppearance& a);
    QString exportTo(const QString& path);
    qsizetype pointsDrawn() const { return points_; }

    static constexpr int kTrailSegments = 12;

public slots:
    void refresh();

private:
    void buildStrips();
    void fitTrajectory(const QList<QPointF>& pts, double& x0, double& x1, double& y1) const;
    void applyPens();

    QValueAxis *x_, *y_;
    QLineSeries* lines_[4] = {};
    QLineSeries *fwdUp_, *fwdDn_, *revUp_, *revDn_;
    QAreaSeries *forward_, *reverse_;
    QLineSeries* history_;
    std::vector<QLineSeries*> trail_;
    QScatterSeries* current_;
    SmaMaterial m_{};
    bool haveMaterial_ = false;
    double sigmaMax_ = 300.0;
    double x0_ = 0, x1_ = 100;
    bool overlapped_ = false;
    QString overlapText_;
    const SampleTable* table_ = nullptr;
    int Tc_ = -1, Sc_ = -1;
    double trail_s_ = 10.0;
    bool live_ = true;
    double r0_ = 0, r1_ = 0;
    std::uint64_t lastVersion_ = ~0ull;
    bool dirty_ = true;
    qsizetype points_ = 0;
    PlotAppearance look_;
};

} // namespace sma::ui
