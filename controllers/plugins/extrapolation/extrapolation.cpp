// Example controller plug-in for vrths: a delay compensator in front of an
// existing controller (default `drc`). It is also the template for writing
// your own plug-in: copy this folder, rename, and build it as a MODULE
// library (see CMakeLists.txt beside this file). It includes only the C ABI's
// C++ wrapper (controllers/plugin/vrths_plugin.hpp): nothing of vrths's C++
// crosses dlopen, so it runs with any vrths that speaks its ABI version.
//
// What it does (Horiuchi's polynomial extrapolation, docs/MODEL.md section 11):
// the reference handed to the inner controller is the reference predicted
// `extrap.delay` seconds ahead by the Lagrange polynomial of order p through
// the last p+1 samples,
//   x_c[k] = sum_{j=0..p} l_j(h) x_r[k-j],  h = delay/T_s,
//   l_j(h) = prod_{m != j} (h + m)/(m - j);
// for p = 3, h = 1 this is x_c = 4x_n - 6x_{n-1} + 4x_{n-2} - x_{n-3}.
// Until p+1 samples exist it passes the reference through.

#include <deque>
#include <memory>

#include "controllers/plugin/vrths_plugin.hpp"

namespace {

using namespace vrths::plugin;

class ExtrapolationCompensator : public Controller {
public:
    ExtrapolationCompensator(std::unique_ptr<Inner> inner, int order, double horizonSamples)
        : m_inner(std::move(inner)), m_order(order) {
        for (int j = 0; j <= order; ++j) {
            double l = 1;
            for (int m = 0; m <= order; ++m)
                if (m != j) l *= (horizonSamples + m) / double(m - j);
            m_weights.push_back(l);
        }
    }

    double update(double x_ref, const Measurement& y) override {
        m_history.push_front(x_ref);
        if (int(m_history.size()) > m_order + 1) m_history.pop_back();
        m_compensated = x_ref;
        if (int(m_history.size()) == m_order + 1) {
            m_compensated = 0;
            for (int j = 0; j <= m_order; ++j) m_compensated += m_weights[size_t(j)] * m_history[size_t(j)];
        }
        return m_inner->update(m_compensated, y);
    }

    std::string checkReference(double maxFrequencyHz) const override {
        return m_inner->checkReference(maxFrequencyHz);
    }

    // Names once, values per sample without allocating.
    std::vector<std::string> signalNames() const override {
        auto names = m_inner->signalNames();
        names.insert(names.begin(), "x_ref_compensated");
        return names;
    }

    void signalValues(double* out, size_t n) const override {
        if (n == 0) return;
        out[0] = m_compensated;
        m_inner->signalValues(out + 1, n - 1);
    }

private:
    std::unique_ptr<Inner> m_inner;
    int m_order;
    std::vector<double> m_weights;
    std::deque<double> m_history;
    double m_compensated = 0;
};

Registration extrapolation() {
    return {
        "extrap",
        "plug-in: polynomial-extrapolation delay compensation of the reference, in front of extrap.inner",
        {Param::text("extrap.inner", "drc", "-", "controller that receives the compensated reference",
                     Check::NonEmpty),
         Param::integer("extrap.order", 3, "-", "order p of the extrapolating polynomial (0..5)",
                        Check::NonNegative),
         Param::real("extrap.delay", 0.004, "s",
                     "time the reference is predicted ahead (default: about drc's own J1 delay on the chirp)",
                     Check::NonNegative)},
        [](const Context& ctx) -> std::unique_ptr<Controller> {
            const long order = ctx.integer("extrap.order");
            if (order > 5) throw ConfigError("extrap.order", ctx.text("extrap.order"), "must be at most 5");
            const std::string inner = ctx.text("extrap.inner");
            if (inner == "extrap") throw ConfigError("extrap.inner", inner, "cannot wrap itself");
            return std::make_unique<ExtrapolationCompensator>(ctx.controller(inner), int(order),
                                                              ctx.real("extrap.delay") / ctx.Ts());
        }};
}

}  // namespace

VRTHS_PLUGIN(extrapolation)
