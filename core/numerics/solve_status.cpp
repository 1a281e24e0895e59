#include "numerics/dogleg_solver.h"

namespace sma::numerics {

const char* solveStatusName(SolveStatus s)
{
    switch (s) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::MaxIterations: return "max-iterations";
    case SolveStatus::Stalled: return "stalled";
    case SolveStatus::NonFinite: return "non-finite";
    }
    return "unknown";
}

} // namespace sma::numerics
