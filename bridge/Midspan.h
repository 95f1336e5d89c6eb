#pragma once
// The midspan deflection of a simply supported span from its modal
// coordinates (docs/MODEL.md section 7: w(x) = sum_n phi_n(x) q_n with
// phi_n(x) = sin(n pi x / L)), at x = L / 2:
//   w(L/2) = sum_{n=1..N} sin(n pi / 2) q_n        downward [m]
// The one formula behind every midspan_k column: the RTHS bridge
// (ModalBridge), the Eigen standard model (StandardVbiModel) and the
// Simbody coupling (forces/BridgeCoupling), each of which keeps its q_n in
// its own vector.

#include <cmath>

namespace vrths {

/// w(L/2) [m] of the span whose N = modesPerSpan modal displacements q_1..q_N
/// [m] stand at q[first], ..., q[first + N - 1] of any vector indexed by [i]
/// (modal index span * N + n - 1: first = span * N).
template <class Modes>
double midspanDeflectionOf(const Modes& q, int first, int modesPerSpan) {
    constexpr double kPi = 3.14159265358979323846;
    double w = 0;
    for (int n = 1; n <= modesPerSpan; ++n) w += std::sin(n * kPi / 2) * q[first + n - 1];
    return w;
}

}  // namespace vrths
