#pragma once
// A C1 curve tabulated on a uniform grid over [0, limit]: the cubic Hermite through each pair of
// nodes (values and slopes), stored in the power basis of the local coordinate so that an
// evaluation is one multiply for the index and a Horner scheme, inline and without allocation.
// Beyond the ends the curve is continued linearly from the end node (NaN passes through).
// Used for the beam's strain and tip deflection (CantileverBeam), which the filters evaluate
// several hundred times per sample; SmaModel calls it directly, without the virtual call.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sma {

class TabulatedCurve {
public:
    TabulatedCurve() = default;
    // value[i], slope[i] (per unit of the argument) at x = i * step, i = 0 .. n; the last node is
    // at `limit` (= n * step up to rounding). Needs n >= 1.
    TabulatedCurve(double step, double limit, const std::vector<double>& value, const std::vector<double>& slope)
        : invStep_(1.0 / step), limit_(limit) {
        const std::size_t n = value.size() - 1;
        if (value.size() < 2 || slope.size() != value.size() || !(step > 0.0))
            throw std::invalid_argument("TabulatedCurve: needs >= 2 nodes with a slope each and a positive step");
        first_ = {value.front(), slope.front()};
        last_ = {value.back(), slope.back()};
        c_.resize(n);
        curvatureUpTo_.resize(n);
        double k = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            //   H(x) = f0 + m0 x + (3 (f1 - f0) - 2 m0 - m1) x^2 + (2 (f0 - f1) + m0 + m1) x^3,  m = slope * step
            const double f0 = value[i], f1 = value[i + 1], m0 = slope[i] * step, m1 = slope[i + 1] * step;
            c_[i] = {f0, m0, 3.0 * (f1 - f0) - 2.0 * m0 - m1, 2.0 * (f0 - f1) + m0 + m1};
            // H'' = (2 c2 + 6 c3 x) / step^2 is linear in x: its largest magnitude is at an end.
            const double a = 2.0 * c_[i][2], b = a + 6.0 * c_[i][3];
            k = std::max(k, std::max(std::abs(a), std::abs(b)) / (step * step));
            curvatureUpTo_[i] = k;
        }
    }

    // The value at x, and in `slope` the derivative of the same cubic (so the slope is exactly
    // the derivative of the values).
    double operator()(double x, double& slope) const {
        if (!(x >= 0.0)) {
            slope = first_[1];
            return first_[0] + slope * x;
        }
        if (x >= limit_) {
            slope = last_[1];
            return last_[0] + slope * (x - limit_);
        }
        // The index as a signed integer: 0 <= u < n here, so the value is the same, and the
        // double <-> signed conversions are one instruction each where the unsigned ones branch
        // (this lookup runs ~10 times per sigma point of the beam's selfsense; docs/decisions.md, 56).
        const double u = x * invStep_;
        const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(c_.size()) - 1;
        const std::ptrdiff_t i = std::min(last, static_cast<std::ptrdiff_t>(u));
        const double t = u - static_cast<double>(i);
        const std::array<double, 4>& c = c_[static_cast<std::size_t>(i)];
        slope = (c[1] + t * (2.0 * c[2] + t * (3.0 * c[3]))) * invStep_;
        return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    }
    double operator()(double x) const {
        double slope;
        return (*this)(x, slope);
    }

    // An upper bound on |d2 curve / dx2| over [lo, hi]: the exact maximum of the cubics' second
    // derivatives over [0, hi] (over the whole of [lo, hi] too, and close to it for a curve whose
    // curvature grows with x); 0 wholly beyond the ends, infinity for NaN or lo > hi.
    double curvatureBound(double lo, double hi) const {
        if (!(lo <= hi)) return std::numeric_limits<double>::infinity();
        if (hi < 0.0 || lo >= limit_) return 0.0;
        const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(c_.size()) - 1;  // signed: as in operator()
        const std::ptrdiff_t i = hi >= limit_ ? last : std::min(last, static_cast<std::ptrdiff_t>(hi * invStep_));
        return curvatureUpTo_[static_cast<std::size_t>(i)];
    }

    double limit() const { return limit_; }
    double step() const { return 1.0 / invStep_; }

private:
    double invStep_ = 1.0, limit_ = 0.0;
    std::array<double, 2> first_{}, last_{};       // value and slope at 0 and at limit
    std::vector<std::array<double, 4>> c_;         // c_[i]: the cubic on [i, i + 1] steps, in t = x / step - i
    std::vector<double> curvatureUpTo_;            // max |H''| over pieces 0 .. i
};

} // namespace sma
