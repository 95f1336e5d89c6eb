#include "ModalBridge.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "Midspan.h"

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Calls f(j, phi_{j+1}) for j = 0..N-1 with phi_n = sin(n theta), by the
/// recurrence sin((n+1) t) = 2 cos(t) sin(n t) - sin((n-1) t): one sin and
/// one cos per call instead of N sines.
template <class F>
inline void forEachModeShape(double theta, int N, F&& f) {
    const double twoCos = 2.0 * std::cos(theta);
    double previous = 0.0;
    double current = std::sin(theta);
    for (int j = 0; j < N; ++j) {
        f(j, current);
        const double next = twoCos * current - previous;
        previous = current;
        current = next;
    }
}

using StepCoefficients = ModalStepCoefficients;

/// Exact zero-order hold of M q̈ + 2 zeta w M q̇ + w^2 M q = P, P held over T
/// (closed-form exp(A T) of the underdamped oscillator).
StepCoefficients zohCoefficients(double w, double zeta, double M, double T) {
    const double sigma = zeta * w;                       // decay rate [1/s]
    const double wd = w * std::sqrt(1.0 - zeta * zeta);  // damped frequency [rad/s]
    const double e = std::exp(-sigma * T);
    const double c = std::cos(wd * T);
    const double s = std::sin(wd * T);
    StepCoefficients k{};
    k.a11 = e * (c + sigma / wd * s);
    k.a12 = e * s / wd;
    k.a21 = -e * w * w / wd * s;
    k.a22 = e * (c - sigma / wd * s);
    // Step response: q = P/(M w^2) (1 - a11), q̇ = P a12 / M. 1 - a11 is
    // written without the cancellation of 1 - cos for small w T.
    const double oneMinusA11 = -std::expm1(-sigma * T) +
                               e * (2.0 * std::sin(0.5 * wd * T) * std::sin(0.5 * wd * T) - sigma / wd * s);
    k.b1 = oneMinusA11 / (M * w * w);
    k.b2 = k.a12 / M;
    return k;
}

/// The coefficients of a linear one-step map (q, q̇, P) -> (q+, q̇+), by
/// applying it to the unit vectors.
template <class Map>
StepCoefficients probe(Map&& map) {
    double q, v;
    StepCoefficients k{};
    map(1.0, 0.0, 0.0, q, v);
    k.a11 = q;
    k.a21 = v;
    map(0.0, 1.0, 0.0, q, v);
    k.a12 = q;
    k.a22 = v;
    map(0.0, 0.0, 1.0, q, v);
    k.b1 = q;
    k.b2 = v;
    return k;
}

/// Chen-Ricles with the force sample P at t_k (docs/MODEL.md section 7), per mode:
/// alpha = 4 (4M + 2TC + T^2 K)^-1 M with C = 2 zeta w M, K = w^2 M.
StepCoefficients chenRiclesCoefficients(double w, double zeta, double M, double T) {
    const double C = 2.0 * zeta * w * M, K = w * w * M;
    const double alpha = 4.0 * M / (4.0 * M + 2.0 * T * C + T * T * K);
    return probe([&](double q, double v, double P, double& q1, double& v1) {
        const double a = (P - C * v - K * q) / M;  // a_k with the new force sample
        v1 = v + T * alpha * a;
        q1 = q + T * v + T * T * alpha * a;
    });
}

/// Newmark average acceleration (gamma = 1/2, beta = 1/4) with P held (P_k+1 = P_k).
StepCoefficients newmarkCoefficients(double w, double zeta, double M, double T) {
    const double C = 2.0 * zeta * w * M, K = w * w * M;
    return probe([&](double q, double v, double P, double& q1, double& v1) {
        const double a = (P - C * v - K * q) / M;
        // M a1 = P - C (v + T/2 (a + a1)) - K (q + T v + T^2/4 (a + a1)), solved for a1:
        const double a1 = (P - C * (v + 0.5 * T * a) - K * (q + T * v + 0.25 * T * T * a)) /
                          (M + 0.5 * T * C + 0.25 * T * T * K);
        q1 = q + T * v + 0.25 * T * T * (a + a1);
        v1 = v + 0.5 * T * (a + a1);
    });
}

}  // namespace

ModalBridge::ModalBridge(const BridgeParams& params, double samplePeriod) : m_params(params) {
    m_params.validate();
    const int K = numSpans(), N = modesPerSpan();
    const double stiffnessRatio = std::sqrt(m_params.flexuralRigidity / m_params.massPerLength);
    m_start.resize(size_t(K));
    m_omega.resize(size_t(K * N));
    for (int k = 0; k < K; ++k) {
        const double L = m_params.spans[size_t(k)];
        m_start[size_t(k)] = m_params.spanStart(k);
        for (int n = 1; n <= N; ++n) {
            const double beta = n * kPi / L;  // wavenumber n pi / L [1/m]
            m_omega[size_t(modeIndex(k, n))] = beta * beta * stiffnessRatio;
        }
    }
    m_step.resize(size_t(K * N));
    m_P.resize(K * N);
    m_state.q = Eigen::VectorXd::Zero(K * N);
    m_state.qdot = Eigen::VectorXd::Zero(K * N);
    setSamplePeriod(samplePeriod);
}

void ModalBridge::checkSpan(int span) const {
    if (span < 0 || span >= numSpans())
        throw std::out_of_range("span index " + std::to_string(span) + " outside 0.." +
                                std::to_string(numSpans() - 1));
}

double ModalBridge::spanLength(int span) const {
    checkSpan(span);
    return m_params.spans[size_t(span)];
}

double ModalBridge::spanStart(int span) const {
    checkSpan(span);
    return m_start[size_t(span)];
}

std::optional<SpanPoint> ModalBridge::spanAt(double xGlobal) const {
    for (int k = 0; k < numSpans(); ++k) {
        const double local = xGlobal - m_start[size_t(k)];
        if (local < 0.0) return std::nullopt;  // before this span: a gap or before the bridge
        if (local <= m_params.spans[size_t(k)]) return SpanPoint{k, local};
    }
    return std::nullopt;  // beyond the last span (or NaN)
}

int ModalBridge::modeIndex(int span, int n) const {
    checkSpan(span);
    if (n < 1 || n > modesPerSpan())
        throw std::out_of_range("mode number " + std::to_string(n) + " outside 1.." +
                                std::to_string(modesPerSpan()));
    return span * modesPerSpan() + n - 1;
}

double ModalBridge::naturalFrequency(int span, int n) const { return m_omega[size_t(modeIndex(span, n))]; }

std::vector<double> ModalBridge::naturalFrequenciesHz() const {
    std::vector<double> f(m_omega.size());
    for (size_t i = 0; i < f.size(); ++i) f[i] = m_omega[i] / (2.0 * kPi);
    return f;
}

double ModalBridge::modalMass(int span) const { return 0.5 * m_params.massPerLength * spanLength(span); }

void ModalBridge::setSamplePeriod(double dt) {
    if (!(dt > 0) || !std::isfinite(dt))
        throw std::invalid_argument("bridge sample period must be finite and > 0, got " + std::to_string(dt));
    m_dt = dt;
    discretize();
}

void ModalBridge::discretize() {
    const double zeta = m_params.dampingRatio;
    for (size_t i = 0; i < m_omega.size(); ++i) {
        const double w = m_omega[i], M = modalMass(int(i) / modesPerSpan());
        switch (m_params.integrator) {
            case BridgeIntegrator::Zoh:
                m_step[i] = zohCoefficients(w, zeta, M, m_dt);
                break;
            case BridgeIntegrator::ChenRicles:
                m_step[i] = chenRiclesCoefficients(w, zeta, M, m_dt);
                break;
            case BridgeIntegrator::Newmark:
                m_step[i] = newmarkCoefficients(w, zeta, M, m_dt);
                break;
        }
    }
}

void ModalBridge::checkSize(const char* what, long size) const {
    if (size != numModes())
        throw std::invalid_argument(std::string(what) + " has " + std::to_string(size) +
                                    " elements, expected " + std::to_string(numModes()));
}

void ModalBridge::addModalLoad(double F, double xGlobal, Eigen::Ref<Eigen::VectorXd> P) const {
    checkSize("addModalLoad: P", P.size());
    const auto at = spanAt(xGlobal);
    if (!at) return;
    const int base = at->span * modesPerSpan();
    forEachModeShape(kPi * at->x / m_params.spans[size_t(at->span)], modesPerSpan(),
                     [&](int j, double phi) { P[base + j] += phi * F; });
}

void ModalBridge::step(double F, double xGlobal) {
    m_P.setZero();
    addModalLoad(F, xGlobal, m_P);
    stepWithModalLoad(m_P);
}

void ModalBridge::stepWithModalLoad(const Eigen::Ref<const Eigen::VectorXd>& P) {
    checkSize("stepWithModalLoad: P", P.size());
    double* q = m_state.q.data();
    double* v = m_state.qdot.data();
    for (size_t i = 0; i < size_t(numModes()); ++i) {
        const StepCoefficients& k = m_step[i];
        const double qi = q[i], vi = v[i], Pi = P[long(i)];
        q[i] = k.a11 * qi + k.a12 * vi + k.b1 * Pi;
        v[i] = k.a21 * qi + k.a22 * vi + k.b2 * Pi;
    }
}

double ModalBridge::deflectionAt(const Eigen::VectorXd& q, double xGlobal) const {
    checkSize("deflectionAt: q", q.size());
    const auto at = spanAt(xGlobal);
    if (!at) return 0.0;
    const int base = at->span * modesPerSpan();
    double w = 0.0;
    forEachModeShape(kPi * at->x / m_params.spans[size_t(at->span)], modesPerSpan(),
                     [&](int j, double phi) { w += phi * q[base + j]; });
    return w;
}

double ModalBridge::deflectionAt(double xGlobal) const { return deflectionAt(m_state.q, xGlobal); }

double ModalBridge::midspanDeflection(int span) const {
    checkSpan(span);
    return midspanDeflectionOf(m_state.q, span * modesPerSpan(), modesPerSpan());
}

}  // namespace vrths
