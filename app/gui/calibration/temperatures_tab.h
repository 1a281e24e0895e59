#pragma once
// Transformation temperatures (thesis 6.2): DSC As, Af, Ms, Mf and, if known, the stress slopes
// CA, CM (empty: the set's). cal::checkTransformationTemperatures says whether the forward and
// reverse strips overlap (at zero stress, or above some stress when CA != CM) and which zone
// algorithm applies; the phase-diagram preview (ui::PhaseDiagramView) draws the strips. Apply
// writes the values into a NEW parameter file.
#include <QWidget>

#include <optional>

#include "calibration/transformation_temperatures.h"
#include "widgets/plot/plot_palette.h"

class QLabel;
class QLineEdit;
class QPushButton;

namespace sma::ui {
class NumberEdit;
class PhaseDiagramView;
} // namespace sma::ui

namespace sma::gui {

class ParamsPicker;
class StatusMessage;

class TemperaturesTab : public QWidget {
    Q_OBJECT
public:
    explicit TemperaturesTab(QWidget* parent = nullptr);

    void setValues(const cal::TransformationTemperatures& t);
    void fillFromSet();  // the chosen set's As..Mf, CA, CM
    bool check();        // runs on every edit; false: the message names the field
    QString applyTo(const QString& outPath);

    const std::optional<cal::TemperatureCheck>& result() const { return check_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    ParamsPicker* paramsPicker() const { return params_; }
    ui::PhaseDiagramView* preview() const { return preview_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);

private:
    std::optional<cal::TransformationTemperatures> values(std::string* error) const;

    ui::NumberEdit *As_, *Af_, *Ms_, *Mf_, *CA_, *CM_, *sd_;
    ParamsPicker* params_;
    QLineEdit* from_;
    QLabel* summary_;
    QPushButton* apply_;
    StatusMessage* msg_;
    ui::PhaseDiagramView* preview_;
    std::optional<cal::TemperatureCheck> check_;
    std::optional<cal::TransformationTemperatures> values_;
};

} // namespace sma::gui
