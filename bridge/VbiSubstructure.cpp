#include "VbiSubstructure.h"

#include <algorithm>

namespace vrths {

std::vector<std::string> midspanColumns(int spans) {
    std::vector<std::string> names;
    for (int k = 0; k < spans; ++k) names.push_back("midspan_" + std::to_string(k + 1));
    return names;
}

VbiSubstructure::VbiSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                                 const TrackIrregularityParams& irregularity, double Ts)
    : m_bridge(bridge, Ts), m_vbi(vbi), m_irregularity(irregularity), m_Ts(Ts) {
    // The vehicle on the table: its mass is what the platen carries.
    m_wheelMass = plant.specimen ? plant.vehicle.wheelMass : 0.0;
    if (plant.specimen) m_masses = plant.vehicle.masses;
    double m = m_wheelMass;
    for (double mi : m_masses) m += mi;
    m_weight = m * vbi.gravity;
    m_load = Eigen::VectorXd::Zero(m_bridge.numModes());
    m_signalNames = {"x_vehicle", "F_I", "y_ref", "irregularity"};
    for (const std::string& name : midspanColumns(m_bridge.numSpans())) m_signalNames.push_back(name);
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

double VbiSubstructure::reference(long, double t, const Measurement& y) {
    // Eq. 12, from the measured accelerations (upward positive).
    double FI = m_vbi.force;
    if (m_vbi.load == LoadKind::QuarterVehicle) {
        FI = m_weight + m_wheelMass * y.a_table;
        for (size_t i = 0; i < m_masses.size() && i < y.a_masses.size(); ++i) FI += m_masses[i] * y.a_masses[i];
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
        m_bridge.stepWithModalLoad(m_load);
    }
    const double xNext = m_vbi.positionAt(t + m_Ts);
    const double z = m_irregularity.active() ? m_irregularity.at(xNext) : 0.0;
    const double target = -m_bridge.deflectionAt(xNext) + z;
    m_signals[2] = target;
    m_signals[3] = z;
    return target;
}

}  // namespace vrths
