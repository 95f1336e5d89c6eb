#pragma once
// Fixed-step classical Runge-Kutta for the Eigen standard models
// (StandardVbiModel, CarStandardModel): the same steps for both, so that
// their results differ only by their equations.

#include <Eigen/Core>

namespace vrths {

/// One RK4 step of dt of ds/dt = f(t, s, ds) from time t, s advanced in
/// place; k1..k4 and tmp are the caller's scratch vectors, sized as s.
template <class Derivative>
void rk4Step(const Derivative& f, double t, Eigen::VectorXd& s, double dt, Eigen::VectorXd& k1,
             Eigen::VectorXd& k2, Eigen::VectorXd& k3, Eigen::VectorXd& k4, Eigen::VectorXd& tmp) {
    f(t, s, k1);
    tmp = s + 0.5 * dt * k1;
    f(t + 0.5 * dt, tmp, k2);
    tmp = s + 0.5 * dt * k2;
    f(t + 0.5 * dt, tmp, k3);
    tmp = s + dt * k3;
    f(t + dt, tmp, k4);
    s += (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
}

/// `substeps` RK4 steps of h / substeps of ds/dt = f(t, s, ds) from time t,
/// s advanced in place; k1..k4 and tmp are the caller's scratch vectors,
/// sized as s, so that a step allocates nothing.
template <class Derivative>
void rk4Advance(const Derivative& f, double t, Eigen::VectorXd& s, double h, long substeps,
                Eigen::VectorXd& k1, Eigen::VectorXd& k2, Eigen::VectorXd& k3, Eigen::VectorXd& k4,
                Eigen::VectorXd& tmp) {
    const double dt = h / double(substeps);
    for (long i = 0; i < substeps; ++i) rk4Step(f, t + double(i) * dt, s, dt, k1, k2, k3, k4, tmp);
}

}  // namespace vrths
