#include "app/gui/calibration/calibration_panel.h"

#include <QFileInfo>
#include <QPushButton>

#include "app/gui/calibration/ann_tab.h"
#include "app/gui/calibration/beam_modulus_tab.h"
#include "app/gui/calibration/control_tuning_tab.h"
#include "app/gui/calibration/heat_fit_tab.h"
#include "app/gui/calibration/noise_tab.h"
#include "app/gui/calibration/q_sweep_tab.h"
#include "app/gui/calibration/stiffness_tab.h"
#include "app/gui/calibration/tab_layout.h"
#include "app/gui/calibration/temperatures_tab.h"
#include "app/gui/calibration/wire_fit_tab.h"

namespace sma::gui {

CalibrationPanel::CalibrationPanel(QWidget* parent)
    : QTabWidget(parent),
      stiffness_(new StiffnessTab(this)),
      beam_(new BeamModulusTab(this)),
      noise_(new NoiseTab(this)),
      qSweep_(new QSweepTab(this)),
      heat_(new HeatFitTab(this)),
      temperatures_(new TemperaturesTab(this)),
      wire_(new WireFitTab(this)),
      ann_(new AnnTab(this)),
      control_(new ControlTuningTab(this)) {
    setObjectName(QStringLiteral("calibrationPanel"));
    setWindowTitle(tr("Calibration"));
    addTab(stiffness_, tr("Stiffness"));
    addTab(beam_, tr("Beam modulus"));
    addTab(noise_, tr("Noise"));
    addTab(qSweep_, tr("Q sweep"));
    addTab(heat_, tr("Heat transfer"));
    addTab(temperatures_, tr("Transformation temperatures"));
    addTab(wire_, tr("Wire"));
    addTab(ann_, tr("ANN"));
    addTab(control_, tr("Controller"));
    setTabToolTip(Stiffness, tr("spring stiffness Ks from load-stretch pairs (thesis 4.3.2)"));
    setTabToolTip(BeamModulus, tr("Young's modulus and EI of the beam from a tensile test (4.4.2)"));
    setTabToolTip(Noise, tr("bias and variance of the measured resistance, known resistor in place (4.3.3a)"));
    setTabToolTip(QSweep, tr("displacement RMSE of a filter over a grid of process noise q (4.3.3b, Fig. 4.11)"));
    setTabToolTip(Heat, tr("fit the convection coefficients to a recording, open loop (4.4.4, Table 4.1, Fig. 4.19)"));
    setTabToolTip(Temperatures, tr("DSC transformation temperatures: zone overlap and zone algorithm (6.2)"));
    setTabToolTip(Wire, tr("fit resistivities, resistance model, pre-stress, heat balance and temperatures jointly to "
                           "recordings with the laser, with intervals (calibrate wire)"));
    setTabToolTip(Ann, tr("the EKF-assisted neural network of thesis 6.3 (ANN-I) or the direct one (ANN-II), trained on "
                          "recordings with the laser, usable as a filter (calibrate ann)"));

    connect(noise_, &NoiseTab::measurementVarianceChosen, this, &CalibrationPanel::measurementVarianceChosen);
    connect(qSweep_, &QSweepTab::processNoiseChosen, this, &CalibrationPanel::processNoiseChosen);
    connect(stiffness_, &StiffnessTab::parameterFileWritten, this, &CalibrationPanel::parameterFileWritten);
    connect(beam_, &BeamModulusTab::parameterFileWritten, this, &CalibrationPanel::parameterFileWritten);
    connect(heat_, &HeatFitTab::parameterFileWritten, this, &CalibrationPanel::parameterFileWritten);
    connect(temperatures_, &TemperaturesTab::parameterFileWritten, this, &CalibrationPanel::parameterFileWritten);
    connect(wire_, &WireFitTab::parameterFileWritten, this, &CalibrationPanel::parameterFileWritten);
    connect(ann_, &AnnTab::annFilterChosen, this, &CalibrationPanel::annFilterChosen);
    setTabToolTip(Control, tr("the displacement controller's gains, tuned on the simulated rig (calibrate control, "
                              "docs/control.md)"));

    useLast_ = new QPushButton(tr("Use the last recording"), this);
    setCornerWidget(useLast_, Qt::TopRightCorner);
    connect(useLast_, &QPushButton::clicked, this, &CalibrationPanel::useLastRecording);
    connect(this, &QTabWidget::currentChanged, this, &CalibrationPanel::updateLastButton);
    updateLastButton();
}

void CalibrationPanel::setLastRecording(const QString& path) {
    last_ = path;
    updateLastButton();
}

void CalibrationPanel::setStartFolder(const QString& dir) { setCalibrationStartFolder(dir); }

void CalibrationPanel::updateLastButton() {
    const int t = currentIndex();
    const bool readsOne = t == Noise || t == QSweep || t == Heat || t == Wire;
    useLast_->setEnabled(readsOne && !last_.isEmpty() && QFileInfo::exists(last_));
    useLast_->setToolTip(last_.isEmpty() ? tr("no run recorded or replayed yet") : tr("open %1 in this tab").arg(last_));
}

bool CalibrationPanel::useLastRecording() {
    if (last_.isEmpty()) return false;
    switch (currentIndex()) {
    case Noise: return noise_->openRecording(last_);
    case QSweep: return qSweep_->openRecording(last_);
    case Heat: return heat_->openRecording(last_);
    case Wire: return wire_->openRecordings({last_});
    default: return false;
    }
}

CalibrationPanel::~CalibrationPanel() = default;

bool CalibrationPanel::isBusy() const { return qSweep_->isRunning() || heat_->isRunning() || wire_->isRunning() || ann_->isRunning() ||
                                                control_->isRunning(); }

void CalibrationPanel::setAppearance(const ui::PlotAppearance& a) {
    stiffness_->setAppearance(a);
    beam_->setAppearance(a);
    noise_->setAppearance(a);
    qSweep_->setAppearance(a);
    heat_->setAppearance(a);
    temperatures_->setAppearance(a);
    wire_->setAppearance(a);
    ann_->setAppearance(a);
    control_->setAppearance(a);
}

} // namespace sma::gui
