#pragma once
// Beam modulus (thesis 4.4.2): a tensile stress-strain record, the linear range detected by
// cal::fitBeamModulus (or given), E with its interval and the flexural rigidity EI = E b h^3 / 12
// for the beam geometry of the chosen set; the stress-strain plot marks the range used.
// Apply writes beam.E_MPa and beam.EI_Nmm2 into a NEW parameter file.
#include <QWidget>

#include <optional>
#include <utility>

#include "calibration/beam_modulus_fit.h"
#include "widgets/plot/plot_palette.h"

class QCheckBox;
class QLabel;
class QPushButton;

namespace sma::ui {
class NumberEdit;
}

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class StatusMessage;

class BeamModulusTab : public QWidget {
    Q_OBJECT
public:
    explicit BeamModulusTab(QWidget* parent = nullptr);

    bool openTensile(const QString& path);  // reads it and fits (range detected unless set)
    // In the units of the file's strain column (strain or strain_pct); none: detect.
    void setRange(std::optional<std::pair<double, double>> range);
    bool fit();
    QString applyTo(const QString& outPath);

    const std::optional<cal::BeamModulusFit>& result() const { return fit_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    ParamsPicker* paramsPicker() const { return params_; }
    CalibrationChart* chart() const { return chart_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);

private:
    void plot();

    QLabel *file_, *result_;
    QCheckBox* useRange_;
    ui::NumberEdit *lo_, *hi_;
    ParamsPicker* params_;
    QPushButton *fitButton_, *apply_;
    StatusMessage* msg_;
    CalibrationChart* chart_;
    QString path_;
    std::optional<cal::TensileData> data_;
    std::optional<cal::BeamModulusFit> fit_;
};

} // namespace sma::gui
