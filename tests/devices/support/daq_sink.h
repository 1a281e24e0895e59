#pragma once
// Collects what a DaqDevice emits (its info, samples, faults, applied outputs and the last
// block's link statistics) for the device tests that drive a board and then inspect it.
#include <QObject>

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "devices/daq/daq_device.h"

namespace sma::dev::test {

struct DaqSink {
    QObject context;
    std::vector<RawSample> samples;
    std::vector<DeviceFault> faults;
    std::optional<DaqInfo> info;
    std::vector<std::pair<double, bool>> outputs;
    proto::LinkStats link;
    explicit DaqSink(DaqDevice* d) {
        QObject::connect(d, &DaqDevice::opened, &context, [this](const DaqInfo& i) { info = i; });
        QObject::connect(d, &DaqDevice::fault, &context, [this](const DeviceFault& f) { faults.push_back(f); });
        QObject::connect(d, &DaqDevice::outputApplied, &context,
                         [this](double f, bool c) { outputs.emplace_back(f, c); });
        QObject::connect(d, &DaqDevice::samplesReady, &context, [this](const RawBlockPtr& b) {
            samples.insert(samples.end(), b->samples.begin(), b->samples.end());
            link = b->link;
        });
    }
    bool has(FaultKind k) const {
        return std::any_of(faults.begin(), faults.end(), [&](const DeviceFault& f) { return f.kind == k; });
    }
};

} // namespace sma::dev::test
