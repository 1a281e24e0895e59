#pragma once
// The mean of the last n values, updated in O(1) a sample: the inadequacy monitor's NIS windows
// (model_adequacy_monitor.h) and the pre-stress gate's copies of them (prestress_gate.h) share it,
// so the gate sees exactly the statistics the monitor warns on.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace sma::est {

class WindowMean {
public:
    void reset(int n) {
        v_.assign(static_cast<std::size_t>(std::max(1, n)), 0.0);
        next_ = 0;
        sum_ = 0;
        seen_ = 0;
    }
    // Adds x; returns the window's mean once it is full, else 0.
    double push(double x) {
        sum_ += x - v_[next_];
        v_[next_] = x;
        next_ = (next_ + 1) % v_.size();
        ++seen_;
        return seen_ >= static_cast<long long>(v_.size()) ? sum_ / static_cast<double>(v_.size()) : 0.0;
    }

private:
    std::vector<double> v_ = std::vector<double>(1, 0.0);
    std::size_t next_ = 0;
    double sum_ = 0;
    long long seen_ = 0;
};

} // namespace sma::est
