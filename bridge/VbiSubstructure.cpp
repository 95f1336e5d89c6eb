#include "VbiSubstructure.h"

#include <algorithm>
#include <cmath>

#include "QuarterVehicleChain.h"

namespace vrths {

std::vector<std::string> midspanColumns(int spans) {
    std::vector<std::string> names;
    for (int k = 0; k < spans; ++k) names.push_back("midspan_" + std::to_string(k + 1));
    return names;
}

VbiSubstructure::VbiSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                                 const TrackIrregularityParams& irregularity, double Ts)
    : m_bridge(bridge, Ts),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_Ts(Ts),
      m_trainIrregularity(m_irregularity, vbi.trainVehicleOffsets()) {
    // The vehicle on the table: its mass is what the platen carries.
    const bool quarter = plant.specimen == SpecimenKind::Quarter;
    m_wheelMass = quarter ? plant.vehicle.wheelMass : 0.0;
    if (quarter) m_masses = plant.vehicle.masses;
    double m = m_wheelMass;
    for (double mi : m_masses) m += mi;
    m_weight = m * vbi.gravity;
    m_load = Eigen::VectorXd::Zero(m_bridge.numModes());
    const int J = vbi.numTrainVehicles(), c = 2 * int(vbi.trainVehicle.masses.size());
    m_trainWeight = vehicleTotalMass(vbi.trainVehicle) * vbi.gravity;
    m_trainChains = Eigen::VectorXd::Zero(J * c);
    for (auto* y : {&m_trainY1, &m_trainY2, &m_trainYNow, &m_trainYNext, &m_trainF0, &m_trainA})
        *y = Eigen::VectorXd::Zero(J);
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp, &m_ds}) *v = Eigen::VectorXd::Zero(c);
    m_trainZ = Eigen::VectorXd::Zero(J);
    m_signalNames = {"x_vehicle", "F_I", "y_ref", "irregularity"};
    for (const std::string& name : midspanColumns(m_bridge.numSpans())) m_signalNames.push_back(name);
    if (vbi.train == TrainKind::Vehicles) m_signalNames.push_back("a_train_carbody_max");
    m_signals.assign(m_signalNames.size(), 0.0);
}

std::vector<std::pair<std::string, double>> VbiSubstructure::signals() const {
    std::vector<std::pair<std::string, double>> s;
    for (size_t i = 0; i < m_signals.size(); ++i) s.push_back({m_signalNames[i], m_signals[i]});
    return s;
}

void VbiSubstructure::signalValues(double* out, size_t n) const {
    std::copy(m_signals.begin(), m_signals.begin() + std::min(n, m_signals.size()), out);
}

size_t VbiSubstructure::previewKnown(double t, double* out, size_t n) const {
    if (!m_irregularity.active()) return 0;
    const long first = std::lround(t / m_Ts);
    const long have = long(m_preview.size());
    if (first < m_previewStart || first > m_previewStart + have) {
        m_preview.clear();
        m_previewStart = first;
    } else if (first > m_previewStart) {
        m_preview.erase(m_preview.begin(), m_preview.begin() + (first - m_previewStart));
        m_previewStart = first;
    }
    while (m_preview.size() < n) {
        const long sample = m_previewStart + long(m_preview.size());
        m_preview.push_back(m_irregularity.at(m_vbi.positionAt(double(sample) * m_Ts + m_Ts)));
    }
    std::copy(m_preview.begin(), m_preview.begin() + long(n), out);
    return n;
}

double VbiSubstructure::trackAt(double x) const {
    return -m_bridge.deflectionAt(x) + (m_irregularity.active() ? m_irregularity.at(x) : 0.0);
}

void VbiSubstructure::addTrainVehicleLoads(double t, double tLoad) {
    double carbodyMax = 0;
    // The numerical vehicles' wheel-rail forces at t_k (header comment).
    const VehicleParams& veh = m_vbi.trainVehicle;
    const long c = m_ds.size();
    const double T = m_Ts, theta = (tLoad - t) / T;
    m_vbi.forEachTrainVehicle(t, [&](int j, double x) {
        // y_j[k]: computed at the end of the last sample from the same bridge state
        const double y = m_samples >= 1 ? m_trainYNext[j] : trackAt(x);
        const double v = m_samples >= 2   ? (3 * y - 4 * m_trainY1[j] + m_trainY2[j]) / (2 * T)
                         : m_samples >= 1 ? (y - m_trainY1[j]) / T
                                          : 0.0;
        const double a = m_samples >= 2 ? (y - 2 * m_trainY1[j] + m_trainY2[j]) / (T * T) : 0.0;
        // ... centred at t_k-1: extrapolated to the load instant t_k + theta T.
        const double aLoad = m_samples >= 3 ? a + (1 + theta) * (a - m_trainA[j]) : a;
        m_trainA[j] = a;
        const double F0 = sprungChainDerivative(veh, y, v, m_trainChains.segment(j * c, c), m_ds);
        // F_0 at the load instant t_k + theta T by linear extrapolation from t_k-1.
        const double F0Load = m_samples >= 1 ? F0 + theta * (F0 - m_trainF0[j]) : F0;
        m_trainF0[j] = F0;
        carbodyMax = std::max(carbodyMax, std::abs(m_ds[c - 1]));
        m_trainYNow[j] = y;
        m_bridge.addModalLoad(m_trainWeight + F0Load + veh.wheelMass * aLoad, x + m_vbi.speed * (tLoad - t),
                              m_load);
    });
    m_signals.back() = carbodyMax;  // a_train_carbody_max
}

void VbiSubstructure::advanceTrainVehicles(double t) {
    // The chains over [t_k, t_k+1], each wheel moving linearly to the new track.
    const long c = m_ds.size();
    m_trainIrregularity.heights(m_vbi.frontAt(t + m_Ts), m_trainZ);
    m_vbi.forEachTrainVehicle(t + m_Ts, [&](int j, double x) {
        const double y = m_trainYNow[j];
        m_trainYNext[j] = -m_bridge.deflectionAt(x) + m_trainZ[j];
        const double v = (m_trainYNext[j] - y) / m_Ts;
        advanceSprungChain(m_vbi.trainVehicle, y, v, m_Ts, m_trainChains.segment(j * c, c), m_k1, m_k2, m_k3,
                           m_k4, m_tmp);
    });
    m_trainY2 = m_trainY1;
    m_trainY1 = m_trainYNow;
}

double VbiSubstructure::reference(long, double t, const Measurement& y) {
    // Eq. 12, from the measured accelerations (upward positive).
    double FI = m_vbi.force;
    if (m_vbi.load == LoadKind::QuarterVehicle) {
        FI = m_weight + m_wheelMass * y.a_table;
        for (size_t i = 0; i < m_masses.size() && i < y.a_masses.size(); ++i)
            FI += m_masses[i] * y.a_masses[i];
    }
    // Recorded before the step: x_vehicle, F_I and the midspans at t_k.
    m_signals[0] = m_vbi.positionAt(t);
    m_signals[1] = FI;
    for (int j = 0; j < m_bridge.numSpans(); ++j) m_signals[size_t(4 + j)] = m_bridge.midspanDeflection(j);
    const double tLoad = m_bridge.integrator() == BridgeIntegrator::ChenRicles ? t : t + 0.5 * m_Ts;
    const double xLoad = m_vbi.positionAt(tLoad);
    if (m_vbi.train == TrainKind::Off) {
        m_bridge.step(FI, xLoad);
    } else {
        m_bridge.modalLoad(FI, xLoad, m_load);
        m_vbi.forEachTrainLoad(tLoad, [this](double x, double F) { m_bridge.addModalLoad(F, x, m_load); });
        if (m_vbi.train == TrainKind::Vehicles) addTrainVehicleLoads(t, tLoad);
        m_bridge.stepWithModalLoad(m_load);
        if (m_vbi.train == TrainKind::Vehicles) advanceTrainVehicles(t);
    }
    ++m_samples;
    const double xNext = m_vbi.positionAt(t + m_Ts);
    const double z = m_irregularity.active() ? m_irregularity.at(xNext) : 0.0;
    const double target = -m_bridge.deflectionAt(xNext) + z;
    m_signals[2] = target;
    m_signals[3] = z;
    return target;
}

}  // namespace vrths
