#include "devices/simulated/simulated_rig_run.h"

#include <QCoreApplication>

#include <cmath>
#include <stdexcept>

#include "devices/psu/analog_programmed_supply.h"
#include "devices/rig/rig_processor.h"
#include "devices/simulated/simulated_daq.h"

namespace sma::dev {

SimulatedRigRun runSimulatedRig(RigConfig config, const Waveform& program, double wireR_ohm) {
    if (config.daqKind != RigConfig::DaqKind::Simulated)
        throw std::invalid_argument("runSimulatedRig: the rig '" + config.name + "' is not a simulated rig");
    config.simulation.realTime = false;
    SimulatedRigRun run;
    // Destroyed in reverse order: the processor before the supply and the DAQ it drives.
    SimulatedDaq daq(config);
    AnalogProgrammedSupply psu(&daq, config.analog);
    RigProcessor proc(config, &daq, &psu, true);

    std::uint64_t last = 0;
    bool got = false;
    double programT = 0.0;
    QObject::connect(&proc, &RigProcessor::processed, [&](const RigBlockPtr& b) {
        run.samples.insert(run.samples.end(), b->samples.begin(), b->samples.end());
        last = b->samples.back().seq;
        programT = b->samples.back().program_t_s;
        got = true;
    });
    QObject::connect(&proc, &RigProcessor::limitApplied, [&](double req, double applied, const QString& why) {
        const double t = run.samples.empty() ? 0.0 : run.samples.back().t_s;
        run.limits.push_back(QStringLiteral("%1 s: %2 V requested, %3 V applied (%4)")
                                 .arg(t, 0, 'f', 2)
                                 .arg(req, 0, 'f', 2)
                                 .arg(applied, 0, 'f', 2)
                                 .arg(why)
                                 .toStdString());
    });
    QObject::connect(&proc, &RigProcessor::fault, [&](const DeviceFault& f) { run.faults.push_back(f.describe().toStdString()); });
    QObject::connect(&daq, &DaqDevice::fault, [&](const DeviceFault& f) { run.faults.push_back(f.describe().toStdString()); });

    proc.begin();
    daq.open();
    psu.open();
    psu.setVoltage(0.0);
    psu.setOutputEnabled(true);
    QCoreApplication::sendPostedEvents();
    proc.arm(false);
    proc.play(program, wireR_ohm);
    QCoreApplication::sendPostedEvents();  // the program's first set-point reaches the DAQ
    daq.startLockStep(config.rateHz);
    if (!run.faults.empty()) throw std::runtime_error("simulated rig: " + run.faults.front());
    // Past the program's end the rig commands 0 V; stop at the first sample that is there.
    const double end_s = program.duration_s();
    while (got && !(programT >= end_s)) {
        QCoreApplication::sendPostedEvents();  // set-points the processor queued for the DAQ
        got = false;
        daq.acknowledge(last);
    }
    proc.end();
    daq.close();
    QCoreApplication::sendPostedEvents();
    return run;
}

} // namespace sma::dev
