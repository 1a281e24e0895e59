#include "devices/common/host_clock.h"

#include <chrono>

namespace sma::dev {

double hostTime_s() {
    static const auto start = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sma::dev
