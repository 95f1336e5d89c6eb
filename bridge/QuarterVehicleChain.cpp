#include "QuarterVehicleChain.h"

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
    sprungChainDerivative(v, xw, vw, s, k1);
    tmp = s + 0.5 * h * k1;
    sprungChainDerivative(v, xw + 0.5 * h * vw, vw, tmp, k2);
    tmp = s + 0.5 * h * k2;
    sprungChainDerivative(v, xw + 0.5 * h * vw, vw, tmp, k3);
    tmp = s + h * k3;
    sprungChainDerivative(v, xw + h * vw, vw, tmp, k4);
    s += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
}

double vehicleTotalMass(const VehicleParams& v) {
    double m = v.wheelMass;
    for (double mi : v.masses) m += mi;
    return m;
}

VehicleParams scaledVehicle(const VehicleParams& v, double factor) {
    VehicleParams s = v;
    s.wheelMass *= factor;
    for (auto* list : {&s.masses, &s.stiffnesses, &s.dampings})
        for (double& x : *list) x *= factor;
    return s;
}

}  // namespace vrths
