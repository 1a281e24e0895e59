#pragma once
// Seeded Gaussian noise for simulated channels. std::normal_distribution's algorithm is
// implementation-defined, so recordings made with a seed would differ between standard
// libraries; Box-Muller on mt19937_64 (whose sequence the standard fixes) does not.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace sma {

class GaussianNoise {
public:
    explicit GaussianNoise(std::uint64_t seed) : rng_(seed) {}
    double operator()(double sd) {
        if (sd <= 0) return 0.0;
        if (hasSpare_) {
            hasSpare_ = false;
            return sd * spare_;
        }
        double u1 = 0;
        do u1 = uniform(); while (u1 <= 0.0);
        const double u2 = uniform();
        const double r = std::sqrt(-2.0 * std::log(u1));
        spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
        hasSpare_ = true;
        return sd * r * std::cos(2.0 * std::numbers::pi * u2);
    }

private:
    double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
    std::mt19937_64 rng_;
    double spare_ = 0;
    bool hasSpare_ = false;
};

} // namespace sma
