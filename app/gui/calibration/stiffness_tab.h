#pragma once
// Spring stiffness (thesis 4.3.2): the operator types (or imports) the load and the stretch of
// each hung mass, fits on demand with cal::fitStiffness (delta on F, Ks = 1 / slope, 95 %
// Student-t interval), sees the data with the fitted line and the residuals, and writes Ks into
// a NEW parameter file (cal::applyStiffness + writeCalibratedParams).
#include <QWidget>

#include <optional>
#include <utility>
#include <vector>

#include "calibration/stiffness_fit.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class StatusMessage;

class StiffnessTab : public QWidget {
    Q_OBJECT
public:
    explicit StiffnessTab(QWidget* parent = nullptr);

    // Replaces the table; massInGrams: the first column is mass_g, else force_N.
    void setPairs(const std::vector<std::pair<double, double>>& pairs, bool massInGrams = true);
    bool importCsv(const QString& path);  // mass_g,delta_mm or force_N,delta_mm
    bool fit();                           // false: the message says why
    QString applyTo(const QString& outPath);  // error text, empty on success

    const std::optional<cal::StiffnessFit>& result() const { return fit_; }
    QString resultText() const;
    QTableWidget* table() const { return table_; }
    StatusMessage* message() const { return msg_; }
    ParamsPicker* paramsPicker() const { return params_; }
    CalibrationChart* fitChart() const { return fitChart_; }
    CalibrationChart* residualChart() const { return residChart_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);

private:
    void addRow(const QString& load = {}, const QString& delta = {});
    void onEdited();
    void updateHeader();
    std::string source() const;
    void plot();

    QComboBox* unit_;
    QTableWidget* table_;
    QPushButton *fitButton_, *apply_;
    QLabel* result_;
    ParamsPicker* params_;
    StatusMessage* msg_;
    CalibrationChart *fitChart_, *residChart_;
    std::optional<cal::StiffnessFit> fit_;
    QString imported_;
    bool editedSinceImport_ = false;
    bool filling_ = false;
};

} // namespace sma::gui
