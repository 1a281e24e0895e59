#pragma once
// Value types shared by every Kalman variant (EKF, UKF, the linear reference):
// fixed-size Eigen vectors/matrices templated on the state size N, the Gaussian
// belief (x, P), the health of a step and the diagnostics record a filter keeps.
//
// Why fixed-size: the SMA estimators run at 100 Hz-1 kHz for hours; fixed-size
// Eigen types live on the stack, so a predict/update step never touches the heap.
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <type_traits>

namespace sma::kf {

template <int N> using Vec = Eigen::Matrix<double, N, 1>;
template <int N> using Mat = Eigen::Matrix<double, N, N>;
template <int M, int N> using MatMN = Eigen::Matrix<double, M, N>;
template <int N> using RowVec = Eigen::Matrix<double, 1, N>;

// Parameters after the first Gaussian<N>& are written as NoDeduce<...> so that
// N is taken from the Gaussian alone and Eigen expressions (F * x, H.transpose())
// can be passed without an explicit .eval().
template <class T> using NoDeduce = std::type_identity_t<T>;

// The belief: mean x and covariance P (thesis 3.6-3.10, 5.7-5.8). Units are the
// state's own (e.g. [T in °C, sigma in MPa] for the 2-state SMA filter).
template <int N> struct Gaussian {
    Vec<N> x = Vec<N>::Zero();
    Mat<N> P = Mat<N>::Identity();
};

// Outcome of one filter step, ordered from good to bad so that the worse of two
// can be taken with worse().
//   Ok        - nothing unusual.
//   Recovered - P was not positive definite and was repaired (eigenvalues clamped);
//               the result is usable but the filter's numerics are stressed.
//   Skipped   - the input was unusable (non-finite measurement); the belief is
//               unchanged and the filter is still healthy.
//   Diverged  - the step produced non-finite numbers or a P that could not be
//               repaired. The belief is left at its value before the step; the
//               filter must say so in its output and be reset.
enum class Health : std::uint8_t { Ok = 0, Recovered = 1, Skipped = 2, Diverged = 3 };

constexpr Health worse(Health a, Health b) { return a > b ? a : b; }
const char* healthName(Health h);

// One logged event. All strings are static literals: logging never allocates.
struct DiagnosticEvent {
    Health health = Health::Ok;
    const char* stage = "";  // e.g. "updateScalar"
    const char* what = "";   // e.g. "P not positive definite; eigenvalues clamped"
    double value = std::numeric_limits<double>::quiet_NaN();  // e.g. the smallest eigenvalue
};

// Optional sink for events (a plain function pointer + context so that nothing
// allocates and core needs no logging library). Called only for non-Ok events.
using DiagnosticSink = void (*)(void* context, const DiagnosticEvent& event);

// What a filter has been through: counters, the last event, and a sticky
// `diverged` flag that only clear() resets (so a filter that diverged once keeps
// saying so until someone resets it).
struct FilterDiagnostics {
    std::int64_t recoveries = 0;
    std::int64_t skipped = 0;
    std::int64_t divergences = 0;
    bool diverged = false;
    DiagnosticEvent last{};
    DiagnosticSink sink = nullptr;
    void* sinkContext = nullptr;

    // Records a non-Ok event (Ok is ignored) and forwards it to the sink.
    void report(Health h, const char* stage, const char* what,
                double value = std::numeric_limits<double>::quiet_NaN());
    // Resets counters, the last event and the diverged flag; keeps the sink.
    void clear();
};

// report() on a possibly-null diagnostics pointer.
inline void reportTo(FilterDiagnostics* d, Health h, const char* stage, const char* what,
                     double value = std::numeric_limits<double>::quiet_NaN())
{
    if (d != nullptr && h != Health::Ok) d->report(h, stage, what, value);
}

template <class Derived> bool allFinite(const Eigen::MatrixBase<Derived>& m)
{
    return m.allFinite();
}

} // namespace sma::kf
