#include "devices/rig/rig_resistance_noise.h"

#include <cmath>
#include <limits>

#include "devices/firmware/sma_daq/fw_oversample.h"
#include "devices/rig/signal_conditioner.h"

namespace sma::dev {

double rigResistanceSd(const RigConfig& rig, double V_wire, double R_ohm) {
    const ConditioningConfig& c = rig.conditioning;
    if (!std::isfinite(c.channelNoise_V))
        throw RigConfigError(rig.source + ": conditioning.channel_noise_V is not given, so the resistance noise "
                                          "of this rig is unknown");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!(R_ohm > 0) || !std::isfinite(V_wire)) return nan;
    const SignalConditioner sc(c);
    const double V_T = V_wire * (R_ohm + c.R0_ohm) / R_ohm;
    if (!std::isfinite(sc.resistance(V_T, V_wire))) return nan;
    const bool averaging = rig.daqKind != RigConfig::DaqKind::Simulated || rig.simulation.adcAveraging;
    const int n = averaging ? smaAdcAverages(static_cast<uint16_t>(std::lround(rig.rateHz))) : 1;
    const double sd = std::sqrt(sc.resistanceVariance(V_T, V_wire, n));
    return std::isfinite(sd) && sd <= c.maxRelativeSdR * R_ohm ? sd : nan;
}

} // namespace sma::dev
