// smasense: the operator's GUI. Until the main window lands (GUI issue), this window runs
// the builtin full-transformation scenario on the plant model and shows its summary.
#include <QApplication>
#include <QLabel>
#include <QMainWindow>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include <sstream>

#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("SMA SelfSense");
    QApplication::setApplicationVersion(SMA_APP_VERSION);

    std::ostringstream os;
    try {
        sma::MaterialParams p = sma::loadParams("thesis-table-3.1");
        sma::Waveform w = sma::loadWaveform("thesis-full");
        sma::SimulationSummary s =
            sma::runSimulatedExperiment(sma::SmaModel(p, sma::SystemKind::Spring), w, {}, nullptr);
        os << "Simulated rig: " << p.name << ", linear spring, waveform " << w.name() << "\n\n"
           << "sigma_max   " << s.sigma_max_MPa << " MPa\n"
           << "T_max       " << s.T_max_C << " °C\n"
           << "sigma_final " << s.sigma_final_MPa << " MPa\n"
           << "displacement " << s.delta_min_mm << " .. " << s.delta_max_mm << " mm\n"
           << "resistance  " << s.R_min_ohm << " .. " << s.R_max_ohm << " ohm\n";
    } catch (const std::exception& e) {
        os << "error: " << e.what();
    }

    QMainWindow win;
    win.setWindowTitle("SMA SelfSense");
    auto* central = new QWidget;
    auto* layout = new QVBoxLayout(central);
    layout->addWidget(new QLabel("<b>SMA SelfSense</b> - plant model check (full main window: see README)"));
    auto* text = new QPlainTextEdit(QString::fromStdString(os.str()));
    text->setReadOnly(true);
    layout->addWidget(text);
    win.setCentralWidget(central);
    win.resize(640, 320);
    win.show();
    return app.exec();
}
