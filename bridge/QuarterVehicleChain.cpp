#include "QuarterVehicleChain.h"

#include <numeric>

#include "models/Rk4.h"

namespace vrths {

double sprungChainDerivative(const VehicleParams& v, double xw, double vw,
                             const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds) {
    const int N = int(v.masses.size());
    double primary = 0;
    for (int i = 0; i < N; ++i) {
        const double xl = i == 0 ? xw : s[2 * (i - 1)], vl = i == 0 ? vw : s[2 * (i - 1) + 1];
        const double F =
            v.stiffnesses[size_t(i)] * (xl - s[2 * i]) + v.dampings[size_t(i)] * (vl - s[2 * i + 1]);
        if (i == 0)
            primary = F;
        else
            ds[2 * (i - 1) + 1] -= F / v.masses[size_t(i - 1)];
        ds[2 * i] = s[2 * i + 1];
        ds[2 * i + 1] = F / v.masses[size_t(i)];
    }
    return primary;
}

void advanceSprungChain(const VehicleParams& v, double xw, double vw, double h, Eigen::Ref<Eigen::VectorXd> s,
                        Eigen::VectorXd& k1, Eigen::VectorXd& k2, Eigen::VectorXd& k3, Eigen::VectorXd& k4,
                        Eigen::VectorXd& tmp) {
    // tau from the step's start: the wheel at xw + tau vw.
    const auto f = [&v, xw, vw](double tau, const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> dx) {
        sprungChainDerivative(v, xw + tau * vw, vw, x, dx);
    };
    rk4Step(f, 0.0, s, h, int(s.size()), k1, k2, k3, k4, tmp);
}

double vehicleTotalMass(const VehicleParams& v) {
    return std::accumulate(v.masses.begin(), v.masses.end(), v.wheelMass);
}

VehicleParams scaledVehicle(const VehicleParams& v, double factor) {
    VehicleParams s = v;
    s.wheelMass *= factor;
    for (auto* list : {&s.masses, &s.stiffnesses, &s.dampings})
        for (double& x : *list) x *= factor;
    return s;
}

}  // namespace vrths
