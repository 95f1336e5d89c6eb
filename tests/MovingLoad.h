#pragma once
// FrybaMovingForce: the analytical response of an undamped simply supported
// Euler-Bernoulli beam to a constant force P moving at constant speed v
// (L. Fryba, Vibration of Solids and Structures under Moving Loads, 1972,
// ch. 1; docs/MODEL.md section 8), the oracle the tests check ModalBridge
// and the vbi runs against:
//
//   w(x, t) = w0 sum_j [sin(j omega t) - (alpha / j) sin(omega_j t)]
//                      / (j^2 (j^2 - alpha^2)) sin(j pi x / L),  0 <= t <= L/v,
//   w0 = 2 P L^3 / (pi^4 EI),  omega = pi v / L,  omega_j = j^2 omega_1,
//   omega_1 = (pi / L)^2 sqrt(EI / m̄),  alpha = omega / omega_1 = pi v / (omega_1 L).
//
// The beam starts at rest and undeflected when the force enters at x = 0,
// t = 0. w is downward positive for P > 0 (ModalBridge's convention). At
// resonance alpha = j the j-th term is replaced by its limit
// [j omega_1 t cos(omega_j t) - sin(omega_j t) / j] / (-2 j^3).

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vrths {

class FrybaMovingForce {
public:
    static constexpr double kPi = 3.14159265358979323846;

    /// L [m], EI [N*m^2], m̄ [kg/m], P [N] (downward positive), v [m/s] > 0;
    /// `terms` series terms j = 1..terms (the terms fall as 1/j^4).
    FrybaMovingForce(double L, double EI, double massPerLength, double P, double v, int terms = 200)
        : m_L(L), m_EI(EI), m_P(P), m_v(v), m_terms(terms) {
        if (!(L > 0) || !(EI > 0) || !(massPerLength > 0) || !(v > 0) || terms < 1)
            throw std::invalid_argument(
                "FrybaMovingForce: L, EI, mass per length, v must be > 0 and terms >= 1");
        m_omega1 = (kPi / L) * (kPi / L) * std::sqrt(EI / massPerLength);
        m_alpha = kPi * v / (m_omega1 * L);
    }

    /// The speed [m/s] for a speed parameter alpha on this beam: v = alpha omega_1 L / pi.
    static double speedForAlpha(double alpha, double L, double EI, double massPerLength) {
        const double omega1 = (kPi / L) * (kPi / L) * std::sqrt(EI / massPerLength);
        return alpha * omega1 * L / kPi;
    }

    double alpha() const { return m_alpha; }                                        // speed parameter [-]
    double crossingTime() const { return m_L / m_v; }                               // L / v [s]
    double staticMidspan() const { return m_P * m_L * m_L * m_L / (48.0 * m_EI); }  // P L^3 / (48 EI) [m]

    /// w(x, t) [m] for 0 <= x <= L, 0 <= t <= L/v (the force on the beam).
    double deflection(double x, double t) const {
        const double w0 = 2.0 * m_P * m_L * m_L * m_L / (kPi * kPi * kPi * kPi * m_EI);
        const double omega = kPi * m_v / m_L;
        const double a = m_alpha;
        double sum = 0.0;
        for (int j = 1; j <= m_terms; ++j) {
            const double jj = double(j) * j;
            const double omegaJ = jj * m_omega1;
            const double shape = std::sin(j * kPi * x / m_L);
            double term;
            if (std::abs(jj - a * a) > 1e-9 * jj) {
                term = (std::sin(j * omega * t) - (a / j) * std::sin(omegaJ * t)) / (jj * (jj - a * a));
            } else {  // resonance alpha = j: the limit alpha -> j of the term
                term = (j * m_omega1 * t * std::cos(omegaJ * t) - std::sin(omegaJ * t) / j) / (-2.0 * jj * j);
            }
            sum += term * shape;
        }
        return w0 * sum;
    }

    /// max over t in [0, L/v] of w(L/2, t) / (P L^3 / (48 EI)), from
    /// `samples` + 1 equally spaced instants.
    double maxMidspanRatio(int samples = 20000) const {
        double best = 0.0;
        const double T = crossingTime();
        for (int i = 0; i <= samples; ++i) best = std::max(best, deflection(0.5 * m_L, T * i / samples));
        return best / staticMidspan();
    }

private:
    double m_L, m_EI, m_P, m_v;
    double m_omega1;  // omega_1 [rad/s]
    double m_alpha;
    int m_terms;
};

}  // namespace vrths
