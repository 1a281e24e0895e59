#pragma once
// Any recorded column against time or against another column (the PlotJuggler habit), for
// one recording or two overlaid (a second recording drawn with the same columns, e.g. the
// same waveform on two wires, or a run before and after a calibration). Against time it is
// the zoomable time plot with min/max decimation; against another column an XY view of
// points, since measured channels are noisy and a line through them is a tangle.
#include <QWidget>

#include <array>
#include <memory>
#include <vector>

#include "app/session/offline_analysis.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QStackedWidget;
class QVBoxLayout;

namespace sma::ui {
class SampleTable;
class TimeSeriesPlot;
class XyPlot;
} // namespace sma::ui

namespace sma::gui {

class ColumnPlotter : public QWidget {
    Q_OBJECT
public:
    explicit ColumnPlotter(QWidget* parent = nullptr);
    ~ColumnPlotter() override;

    // slot 0: the analysed recording; slot 1: the overlaid one (null removes it).
    void setRecording(int slot, const app::RecordingPtr& rec, const QString& label);
    bool openOverlay(const QString& path, QString* error = nullptr); // reads it into slot 1
    // x: "t_s" for time or a column name; y: a column name. False if a name is unknown.
    bool plot(const QString& x, const QString& y);
    QStringList columns() const; // of slot 0 (and of slot 1 where it has more)
    qsizetype pointsDrawn() const;
    bool againstTime() const;
    void setAppearance(const ui::PlotAppearance& a);
    void refresh(); // redraws what changed (a new size: at its resolution); cheap otherwise

signals:
    void message(QString text);

private:
    void fillCombos();
    void replot();

    std::array<app::RecordingPtr, 2> recs_;
    std::array<QString, 2> labels_;
    QComboBox *x_, *y_;
    QLabel* overlayLabel_;
    QStackedWidget* stack_;
    QVBoxLayout *timeHost_, *xyHost_;
    ui::TimeSeriesPlot* time_ = nullptr;
    ui::XyPlot* xy_ = nullptr;
    std::vector<std::unique_ptr<ui::SampleTable>> tables_;
    ui::PlotAppearance look_;
    QString lastDir_;
};

} // namespace sma::gui
