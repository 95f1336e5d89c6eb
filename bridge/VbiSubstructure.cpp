#include "VbiSubstructure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "QuarterVehicleChain.h"
#include "models/InterfaceForce.h"
#include "models/Specimen.h"

namespace vrths {

std::vector<std::string> midspanColumns(int spans) {
    std::vector<std::string> names;
    for (int k = 0; k < spans; ++k) names.push_back("midspan_" + std::to_string(k + 1));
    return names;
}

std::vector<std::string> vbiColumns(int axles, int spans, bool trainVehicles) {
    const std::pair<const char*, const char*> kinds[] = {
        {"F_I", "F_I_"}, {"y_ref", "y_axle_"}, {"irregularity", "irregularity_"}};  // one axle, several
    std::vector<std::string> names{"x_vehicle"};
    for (const auto& [one, stem] : kinds)
        for (int i = 1; i <= axles; ++i) names.push_back(axles == 1 ? one : stem + std::to_string(i));
    for (const std::string& name : midspanColumns(spans)) names.push_back(name);
    if (trainVehicles) names.push_back("a_train_carbody_max");
    return names;
}

VbiSubstructure::VbiSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                                 const TrackIrregularityParams& irregularity, double Ts)
    : m_bridge(bridge, Ts),
      m_vbi(vbi),
      m_irregularity(irregularity),
      m_Ts(Ts),
      m_tables(plant.numTables()),
      m_trainIrregularity(m_irregularity, vbi.trainVehicleOffsets()) {
    // The specimen's axles and the tables they stand on (the bare table: one
    // axle without weight on its one table).
    const SpecimenDescription d = describeSpecimen(plant);
    const int axles = std::max(1, d.numWheelsets());
    if (vbi.physicalAxles != axles || vbi.physicalAxle < 0 ||
        size_t(vbi.physicalAxle + axles) > vbi.axleOffsets.size())
        throw std::invalid_argument("VbiSubstructure: the consist's physical axles (" +
                                    std::to_string(vbi.physicalAxles) + ") are not the specimen's " +
                                    std::to_string(axles) + " wheel set(s)");
    m_onTable.resize(size_t(m_tables));
    for (int i = 0; i < axles; ++i) {
        m_offset.push_back(vbi.axleOffsets[size_t(vbi.physicalAxle + i)]);
        const bool wheelset = i < d.numWheelsets();
        m_axleWeight.push_back(wheelset ? d.wheelsets[size_t(i)].weight * vbi.gravity : 0.0);
        const int table = wheelset ? d.wheelsets[size_t(i)].table : 0;
        if (table < 0 || table >= m_tables)
            throw std::invalid_argument("VbiSubstructure: wheel set " + std::to_string(i + 1) +
                                        " stands on table " + std::to_string(table + 1) + " of " +
                                        std::to_string(m_tables));
        m_onTable[size_t(table)].push_back(i);
    }
    for (int j = 0; j < m_tables; ++j) {
        if (m_onTable[size_t(j)].empty())
            throw std::invalid_argument("VbiSubstructure: table " + std::to_string(j + 1) +
                                        " carries no axle");
        m_platenMass.push_back(plant.tableParams(j).platenMass);
    }
    m_axleLoad.assign(size_t(axles), 0.0);
    m_target.assign(size_t(axles), 0.0);
    m_load = Eigen::VectorXd::Zero(m_bridge.numModes());
    const int J = vbi.numTrainVehicles(), c = 2 * int(vbi.trainVehicle.masses.size());
    m_trainWeight = vehicleTotalMass(vbi.trainVehicle) * vbi.gravity;
    m_trainChains = Eigen::VectorXd::Zero(J * c);
    for (auto* y : {&m_trainY1, &m_trainY2, &m_trainYNow, &m_trainYNext, &m_trainF0, &m_trainA})
        *y = Eigen::VectorXd::Zero(J);
    for (auto* v : {&m_k1, &m_k2, &m_k3, &m_k4, &m_tmp, &m_ds}) *v = Eigen::VectorXd::Zero(c);
    m_trainZ = Eigen::VectorXd::Zero(J);
    m_signalNames = vbiColumns(axles, m_bridge.numSpans(), vbi.train == TrainKind::Vehicles);
    m_signals.assign(m_signalNames.size(), 0.0);
    m_preview.resize(size_t(m_tables));
    m_previewStart.assign(size_t(m_tables), 0);
}

std::vector<std::pair<std::string, double>> VbiSubstructure::signals() const {
    std::vector<std::pair<std::string, double>> s;
    for (size_t i = 0; i < m_signals.size(); ++i) s.push_back({m_signalNames[i], m_signals[i]});
    return s;
}

void VbiSubstructure::signalValues(double* out, size_t n) const {
    std::copy(m_signals.begin(), m_signals.begin() + long(std::min(n, m_signals.size())), out);
}

size_t VbiSubstructure::previewKnownOf(size_t channel, double t, double* out, size_t n) const {
    if (!m_irregularity.active() || channel >= size_t(m_tables)) return 0;
    std::vector<double>& cache = m_preview[channel];
    long& start = m_previewStart[channel];
    const long first = std::lround(t / m_Ts);
    const long have = long(cache.size());
    if (first < start || first > start + have) {
        cache.clear();
        start = first;
    } else if (first > start) {
        cache.erase(cache.begin(), cache.begin() + (first - start));
        start = first;
    }
    const std::vector<int>& on = m_onTable[channel];
    while (cache.size() < n) {
        const double tTarget = double(start + long(cache.size())) * m_Ts + m_Ts;
        double sum = 0;
        for (int i : on) sum += m_irregularity.at(axleAt(size_t(i), tTarget));
        cache.push_back(sum / double(on.size()));
    }
    std::copy(cache.begin(), cache.begin() + long(n), out);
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

double VbiSubstructure::reference(long k, double t, const Measurement& y) {
    if (m_tables != 1)
        throw std::logic_error("VbiSubstructure: a specimen on several tables takes references() together");
    double xr = 0;
    references(k, t, &y, &xr);
    return xr;
}

void VbiSubstructure::references(long, double t, const Measurement* y, double* xr) {
    // Each table's interface force from its own load cell and accelerometer,
    // split over its axles (header comment).
    for (int j = 0; j < m_tables; ++j) {
        const std::vector<int>& on = m_onTable[size_t(j)];
        const double FL = interfaceForce(y[j], m_platenMass[size_t(j)]);
        for (int i : on)
            m_axleLoad[size_t(i)] = m_vbi.load == LoadKind::QuarterVehicle
                                        ? m_axleWeight[size_t(i)] + FL / double(on.size())
                                        : m_vbi.force;
    }
    // Recorded before the step: x_vehicle, the loads and the midspans at t_k
    // (vbiColumns: the n loads, targets and irregularities, then the midspans).
    const size_t n = m_axleLoad.size();
    m_signals[0] = axleAt(0, t);
    for (size_t i = 0; i < n; ++i) m_signals[1 + i] = m_axleLoad[i];
    for (int s = 0; s < m_bridge.numSpans(); ++s)
        m_signals[1 + 3 * n + size_t(s)] = m_bridge.midspanDeflection(s);
    const double tLoad = m_bridge.integrator() == BridgeIntegrator::ChenRicles ? t : t + 0.5 * m_Ts;
    m_load.setZero();
    for (size_t i = 0; i < n; ++i) m_bridge.addModalLoad(m_axleLoad[i], axleAt(i, tLoad), m_load);
    m_vbi.forEachTrainLoad(tLoad, [this](double x, double F) { m_bridge.addModalLoad(F, x, m_load); });
    if (m_vbi.train == TrainKind::Vehicles) addTrainVehicleLoads(t, tLoad);
    m_bridge.stepWithModalLoad(m_load);
    if (m_vbi.train == TrainKind::Vehicles) advanceTrainVehicles(t);
    ++m_samples;
    // The targets for t_k+1 under each axle, each table's the mean of its axles'.
    for (size_t i = 0; i < n; ++i) {
        const double x = axleAt(i, t + m_Ts);
        const double z = m_irregularity.active() ? m_irregularity.at(x) : 0.0;
        m_target[i] = -m_bridge.deflectionAt(x) + z;
        m_signals[1 + n + i] = m_target[i];
        m_signals[1 + 2 * n + i] = z;
    }
    for (int j = 0; j < m_tables; ++j) {
        const std::vector<int>& on = m_onTable[size_t(j)];
        double sum = 0;
        for (int i : on) sum += m_target[size_t(i)];
        xr[j] = sum / double(on.size());
    }
}

}  // namespace vrths
