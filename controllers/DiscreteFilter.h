#pragma once
// DiscreteTransferFunction: a causal discrete filter
//   H(z) = (b0 + b1 z^-1 + ... + bn z^-n) / (1 + a1 z^-1 + ... + an z^-n)
// run in transposed direct form II (one state per order):
//   y[k] = b0 x[k] + s1[k],  s_i[k+1] = b_i x[k] - a_i y[k] + s_{i+1}[k].
// step() is the only method that changes state; reset() returns to rest.
//
// tustin() maps a proper continuous transfer function N(s)/D(s) to it with
// the bilinear substitution s = (2/T_s)(1 - z^-1)/(1 + z^-1): stable poles
// stay stable, the filter is proper and causal, and the frequency axis is
// warped as w_d = (2/T_s) atan(w T_s / 2) (under 1 % below 50 Hz at 1 kHz).

#include <complex>
#include <vector>

namespace vrths {

/// Polynomial coefficients in ascending powers (c[0] + c[1] s + ...).
using Polynomial = std::vector<double>;

/// p(s) evaluated at a complex point.
std::complex<double> evaluatePolynomial(const Polynomial& p, std::complex<double> s);
/// Product of two polynomials.
Polynomial multiply(const Polynomial& a, const Polynomial& b);

class DiscreteTransferFunction {
public:
    DiscreteTransferFunction() = default;
    /// b, a in powers of z^-1; a[0] must be non-zero (both are scaled by 1/a[0]).
    DiscreteTransferFunction(std::vector<double> b, std::vector<double> a);

    double step(double x);
    void reset();
    /// Output the next step() would give for input x, without changing state.
    double peek(double x) const { return m_b[0] * x + (m_s.empty() ? 0.0 : m_s[0]); }
    /// H(exp(j w T_s)) for w [rad/s].
    std::complex<double> frequencyResponse(double omega, double Ts) const;

    const std::vector<double>& numerator() const { return m_b; }
    const std::vector<double>& denominator() const { return m_a; }

private:
    std::vector<double> m_b{0.0}, m_a{1.0};
    std::vector<double> m_s;  // transposed direct form II states
};

/// Bilinear (Tustin) discretization of N(s)/D(s), deg N <= deg D.
DiscreteTransferFunction tustin(const Polynomial& num, const Polynomial& den, double Ts);

}  // namespace vrths
