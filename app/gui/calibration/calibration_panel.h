#pragma once
// The guided calibration workflows of thesis 4.3.2, 4.3.3, 4.4.2-4.4.4 and 6.2, one tab each, on
// the pure functions of core/calibration (docs/calibration.md, "Calibration panels"). Long
// workflows (q sweep, heat fit) run on a worker thread with progress and Cancel. A workflow that
// changes the parameter set writes a NEW file with the fit recorded in it; the two filter
// settings it finds (r, q) are offered to the filter panel through signals.
#include <QTabWidget>

#include "widgets/plot/plot_palette.h"

class QPushButton;

namespace sma::gui {

class AnnTab;
class ControlTuningTab;
class BeamModulusTab;
class HeatFitTab;
class NoiseTab;
class QSweepTab;
class StiffnessTab;
class TemperaturesTab;
class WireFitTab;

class CalibrationPanel : public QTabWidget {
    Q_OBJECT
public:
    enum Tab { Stiffness, BeamModulus, Noise, QSweep, Heat, Temperatures, Wire, Ann, Control };

    explicit CalibrationPanel(QWidget* parent = nullptr);
    ~CalibrationPanel() override;

    void showTab(Tab t) { setCurrentIndex(int(t)); }
    // The current run's (or the last) recording: "Use the last recording" opens it in the tabs
    // that read a recording (noise, Q sweep, heat transfer, wire).
    void setLastRecording(const QString& path);
    QString lastRecording() const { return last_; }
    bool useLastRecording(); // in the current tab; false if there is none or the tab reads none
    void setStartFolder(const QString& dir); // where the file dialogs start before a file was opened
    void setAppearance(const ui::PlotAppearance& a);
    bool isBusy() const;  // a sweep or a fit is running

    StiffnessTab* stiffness() const { return stiffness_; }
    BeamModulusTab* beamModulus() const { return beam_; }
    NoiseTab* noise() const { return noise_; }
    QSweepTab* qSweep() const { return qSweep_; }
    HeatFitTab* heat() const { return heat_; }
    TemperaturesTab* temperatures() const { return temperatures_; }
    WireFitTab* wire() const { return wire_; }
    AnnTab* ann() const { return ann_; }
    ControlTuningTab* control() const { return control_; }

signals:
    void measurementVarianceChosen(double r_ohm2);  // Noise: "use as filter r"
    void processNoiseChosen(double q);              // Q sweep: "use the best q"
    void parameterFileWritten(const QString& path); // any Apply
    void annFilterChosen(const QString& filterName); // ANN: "ann:<net.json>" for runs and analysis

private:
    void updateLastButton();

    StiffnessTab* stiffness_;
    BeamModulusTab* beam_;
    NoiseTab* noise_;
    QSweepTab* qSweep_;
    HeatFitTab* heat_;
    TemperaturesTab* temperatures_;
    WireFitTab* wire_;
    QPushButton* useLast_;
    QString last_;
    AnnTab* ann_;
    ControlTuningTab* control_;
};

} // namespace sma::gui
