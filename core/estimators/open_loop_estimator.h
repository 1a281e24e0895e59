#pragma once
// "openloop": the model alone, driven by the measured voltage, never corrected by the
// measurement. Every filter is compared with it: a filter that does not beat it did not help.
#include "estimators/estimator.h"
#include "sim/plant_simulator.h"

namespace sma::est {

class OpenLoopEstimator final : public Estimator {
public:
    OpenLoopEstimator(const SmaModel& model, double substep_s = 1e-3);
    std::string name() const override { return "openloop"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;

private:
    PlantSimulator sim_;
    Estimate estimate_;
    double lastT_ = 0, lastV_ = 0;
    bool started_ = false;
};

} // namespace sma::est
