#pragma once
// FrybaMovingForce: the analytical response of an undamped simply supported
// Euler-Bernoulli beam to a constant force P moving at constant speed v
// (L. Fryba, Vibration of Solids and Structures under Moving Loads, 1972,
// ch. 1; docs/MODEL.md section 8), for validating ModalBridge:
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
// Plain C++.

namespace vrths {

class FrybaMovingForce {
public:
    /// L [m], EI [N*m^2], m̄ [kg/m], P [N] (downward positive), v [m/s] > 0;
    /// `terms` series terms j = 1..terms (the terms fall as 1/j^4).
    FrybaMovingForce(double L, double EI, double massPerLength, double P, double v, int terms = 200);

    /// The speed [m/s] for a speed parameter alpha on this beam: v = alpha omega_1 L / pi.
    static double speedForAlpha(double alpha, double L, double EI, double massPerLength);

    double alpha() const { return m_alpha; }           // speed parameter [-]
    double crossingTime() const { return m_L / m_v; }  // L / v [s]
    double staticMidspan() const;                      // P L^3 / (48 EI) [m]
    /// w(x, t) [m] for 0 <= x <= L, 0 <= t <= L/v (the force on the beam).
    double deflection(double x, double t) const;
    /// max over t in [0, L/v] of w(L/2, t) / (P L^3 / (48 EI)), from
    /// `samples` + 1 equally spaced instants.
    double maxMidspanRatio(int samples = 20000) const;

private:
    double m_L, m_EI, m_P, m_v;
    double m_omega1;  // omega_1 [rad/s]
    double m_alpha;
    int m_terms;
};

}  // namespace vrths
