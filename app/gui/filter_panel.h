#pragma once
// The filter: the estimator variant (the recommended "selfsense" first, the thesis variants
// selectable), Q = q I, the measurement variance r, the initial state (the parameter set's
// initial_state fields, edited here or in the parameter editor), how well the set is known
// (its uncertainty fields: the selfsense priors), the bias system, and which parameter set is
// in use with its validity.
#include <QWidget>

#include "app/session/session_settings.h"

class QComboBox;
class QGroupBox;
class QLabel;
class QCheckBox;

namespace sma::ui {
class NumberEdit;
}

namespace sma::gui {

class FilterPanel : public QWidget {
    Q_OBJECT
public:
    explicit FilterPanel(QWidget* parent = nullptr);

    app::FilterChoice choice() const;
    void setChoice(const app::FilterChoice& c);
    // Adds a filter that is not built in ("ann:<net.json>") and selects it.
    void addFilter(const QString& name);
    SystemKind system() const;
    void setSystem(SystemKind k);
    // Shows the set in use (name, valid or the first error), its initial state and uncertainty.
    void showParams(const QString& name, bool valid, const QString& firstError, const InitialState& init,
                    const ParameterUncertainty& known);
    void setRunning(bool running);

signals:
    void changed();
    // A field of the set edited here: "initial_state.T0_C", "27" or "uncertainty.h_rel_sd", "0.05".
    void fieldEdited(QString field, QString text);
    void editParamsRequested();
    void systemChanged(sma::SystemKind k);

private:
    QGroupBox* buildInitialStateBox();
    QGroupBox* buildUncertaintyBox();
    void connectSetFields();
    QComboBox* filter_;
    ui::NumberEdit* processNoise_;
    ui::NumberEdit* measurementVariance_;
    QCheckBox* regen_;
    QComboBox* system_;
    QLabel* params_;
    ui::NumberEdit *T0_, *sigma0_, *xi0_, *xiS0_;
    ui::NumberEdit *hSd_, *cvSd_, *tSd_, *rsSd_, *kSd_;
};

} // namespace sma::gui
