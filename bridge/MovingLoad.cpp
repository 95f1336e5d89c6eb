#include "MovingLoad.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vrths {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

FrybaMovingForce::FrybaMovingForce(double L, double EI, double massPerLength, double P, double v, int terms)
    : m_L(L), m_EI(EI), m_P(P), m_v(v), m_terms(terms) {
    if (!(L > 0) || !(EI > 0) || !(massPerLength > 0) || !(v > 0) || terms < 1)
        throw std::invalid_argument("FrybaMovingForce: L, EI, mass per length, v must be > 0 and terms >= 1");
    m_omega1 = (kPi / L) * (kPi / L) * std::sqrt(EI / massPerLength);
    m_alpha = kPi * v / (m_omega1 * L);
}

double FrybaMovingForce::speedForAlpha(double alpha, double L, double EI, double massPerLength) {
    const double omega1 = (kPi / L) * (kPi / L) * std::sqrt(EI / massPerLength);
    return alpha * omega1 * L / kPi;
}

double FrybaMovingForce::staticMidspan() const { return m_P * m_L * m_L * m_L / (48.0 * m_EI); }

double FrybaMovingForce::deflection(double x, double t) const {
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

double FrybaMovingForce::maxMidspanRatio(int samples) const {
    double best = 0.0;
    const double T = crossingTime();
    for (int i = 0; i <= samples; ++i) best = std::max(best, deflection(0.5 * m_L, T * i / samples));
    return best / staticMidspan();
}

}  // namespace vrths
