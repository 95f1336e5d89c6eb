#include "DiscreteFilter.h"

#include <algorithm>
#include <stdexcept>

namespace vrths {

std::complex<double> evaluatePolynomial(const Polynomial& p, std::complex<double> s) {
    std::complex<double> v = 0;
    for (size_t i = p.size(); i-- > 0;) v = v * s + p[i];  // Horner
    return v;
}

Polynomial multiply(const Polynomial& a, const Polynomial& b) {
    if (a.empty() || b.empty()) return {};
    Polynomial c(a.size() + b.size() - 1, 0.0);
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
    return c;
}

DiscreteTransferFunction::DiscreteTransferFunction(std::vector<double> b, std::vector<double> a)
    : m_b(std::move(b)), m_a(std::move(a)) {
    if (m_a.empty() || m_a[0] == 0.0 || m_b.empty())
        throw std::invalid_argument("DiscreteTransferFunction: a[0] must be non-zero, b non-empty");
    const size_t n = std::max(m_a.size(), m_b.size());
    m_b.resize(n, 0.0);
    m_a.resize(n, 0.0);
    const double a0 = m_a[0];
    for (double& v : m_b) v /= a0;
    for (double& v : m_a) v /= a0;
    m_s.assign(n - 1, 0.0);
}

double DiscreteTransferFunction::step(double x) {
    const double y = peek(x);
    const size_t n = m_s.size();
    for (size_t i = 0; i < n; ++i) m_s[i] = m_b[i + 1] * x - m_a[i + 1] * y + (i + 1 < n ? m_s[i + 1] : 0.0);
    return y;
}

void DiscreteTransferFunction::reset() { std::fill(m_s.begin(), m_s.end(), 0.0); }

std::complex<double> DiscreteTransferFunction::frequencyResponse(double omega, double Ts) const {
    const std::complex<double> zinv = std::exp(std::complex<double>(0, -omega * Ts));
    return evaluatePolynomial(m_b, zinv) / evaluatePolynomial(m_a, zinv);
}

DiscreteTransferFunction tustin(const Polynomial& num, const Polynomial& den, double Ts) {
    if (den.empty() || den.back() == 0.0 || num.size() > den.size())
        throw std::invalid_argument("tustin: need a proper N(s)/D(s) with a non-zero leading D coefficient");
    const size_t n = den.size() - 1;  // order
    const double c = 2.0 / Ts;
    // s^i -> c^i (1 - q)^i (1 + q)^(n - i), q = z^-1, after multiplying by (1 + q)^n.
    auto mapped = [&](const Polynomial& p) {
        Polynomial out(n + 1, 0.0);
        for (size_t i = 0; i < p.size(); ++i) {
            Polynomial term{1.0};
            double ci = 1.0;
            for (size_t k = 0; k < i; ++k) {
                term = multiply(term, {1.0, -1.0});
                ci *= c;
            }
            for (size_t k = i; k < n; ++k) term = multiply(term, {1.0, 1.0});
            for (size_t k = 0; k < term.size(); ++k) out[k] += p[i] * ci * term[k];
        }
        return out;
    };
    return DiscreteTransferFunction(mapped(num), mapped(den));
}

}  // namespace vrths
