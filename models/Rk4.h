#pragma once
// The one fixed-step classical Runge-Kutta of vrths: every Eigen model
// (ReferenceModel, StandardVbiModel, the train's quarter-vehicle chains,
// any specimen on its ideal tables) takes its steps here, so their results
// differ only by their equations.
//
// A state is anything indexed by [i] for i < n: a raw array (double*), an
// Eigen vector or a segment of one. Each stage is formed element by element
// in the order of the classical scheme,
//   k1 = f(t, x)
//   k2 = f(t + h/2, x + (h/2) k1)
//   k3 = f(t + h/2, x + (h/2) k2)
//   k4 = f(t + h, x + h k3)
//   x += (h/6) (((k1 + 2 k2) + 2 k3) + k4),
// the same operations in the same order as Eigen's expression
// `x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)`. f(t, x, dx) writes dx/dt;
// it may return a count (a clamped valve: ReferenceModel), summed over the
// stages and returned by the step.

#include <type_traits>
#include <utility>

namespace vrths {

namespace rk4detail {

/// f(args...) as a count: its result, or 0 when it returns nothing.
template <class F, class... Args>
long countOf(const F& f, Args&&... args) {
    if constexpr (std::is_void_v<std::invoke_result_t<const F&, Args&&...>>) {
        f(std::forward<Args>(args)...);
        return 0;
    } else {
        return long(f(std::forward<Args>(args)...));
    }
}

}  // namespace rk4detail

/// One RK4 step of dt from time t of dx/dt = f(t, x, dx) for a state of n
/// values, x advanced in place; k1..k4 and tmp are the caller's scratch of
/// n values each, so that a step allocates nothing. Returns the sum of f's
/// counts over the four stages (0 when f returns nothing).
template <class F, class State, class Stage>
long rk4Step(const F& f, double t, State& x, double dt, int n, Stage& k1, Stage& k2, Stage& k3, Stage& k4,
             Stage& tmp) {
    const double half = 0.5 * dt, sixth = dt / 6.0;
    long count = rk4detail::countOf(f, t, x, k1);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + half * k1[i];
    count += rk4detail::countOf(f, t + half, tmp, k2);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + half * k2[i];
    count += rk4detail::countOf(f, t + half, tmp, k3);
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + dt * k3[i];
    count += rk4detail::countOf(f, t + dt, tmp, k4);
    for (int i = 0; i < n; ++i) x[i] += sixth * (((k1[i] + 2 * k2[i]) + 2 * k3[i]) + k4[i]);
    return count;
}

/// `substeps` RK4 steps of h / substeps from time t (step i from
/// t + i h / substeps), x advanced in place; returns the summed counts.
template <class F, class State, class Stage>
long rk4Advance(const F& f, double t, State& x, double h, long substeps, int n, Stage& k1, Stage& k2,
                Stage& k3, Stage& k4, Stage& tmp) {
    const double dt = h / double(substeps);
    long count = 0;
    for (long i = 0; i < substeps; ++i)
        count += rk4Step(f, t + double(i) * dt, x, dt, n, k1, k2, k3, k4, tmp);
    return count;
}

}  // namespace vrths
