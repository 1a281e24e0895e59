#pragma once
// The simulated rig run the way the product runs it - SimulatedDaq (the plant behind the thesis
// signal chain: dividers, 10-bit ADC, channel noise), the analog drive and the RigProcessor
// (conditioning (4.2), limits, the interlock, the heating program) - in the calling thread, in
// lock step, as fast as possible. What `smasense-cli evaluate --chain rig` scores: the same
// samples a live session on the simulated rig would record, with the plant's truth.
//
// The devices' queued set-points are delivered between blocks (QCoreApplication::
// sendPostedEvents), as the DAQ's I/O thread delivers them live; the calling thread must be
// the main thread of a QCoreApplication or a QThread.
#include <string>
#include <vector>

#include "devices/common/sample_blocks.h"
#include "devices/rig/rig_config.h"
#include "waveform/waveform.h"

namespace sma::dev {

struct SimulatedRigRun {
    std::vector<RigSample> samples;     // from t = 0 to the program's end
    std::vector<std::string> limits;    // every limit the rig applied ("t s: reason"), in order
    std::vector<std::string> faults;
};

// config: a simulated rig (daqKind Simulated; realTime is forced off). wireR_ohm: the R the rig
// assumes before it measures one (LiveRig::playProgram). Throws std::runtime_error when the
// plant cannot be made (an invalid parameter set).
SimulatedRigRun runSimulatedRig(RigConfig config, const Waveform& program, double wireR_ohm);

} // namespace sma::dev
