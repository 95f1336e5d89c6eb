#include "CarSubstructure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "VbiSubstructure.h"
#include "models/Specimen.h"

namespace vrths {

CarSubstructure::CarSubstructure(const BridgeParams& bridge, const VbiParams& vbi, const PlantParams& plant,
                                 const TrackIrregularityParams& irregularity, double Ts)
    : m_bridge(bridge, Ts), m_vbi(vbi), m_irregularity(irregularity), m_Ts(Ts), m_tables(plant.numTables()) {
    if (!plant.isCar() || vbi.axleOffsets.size() != 4)
        throw std::invalid_argument("CarSubstructure: the plant is not the car on its four axles");
    for (int j = 0; j < m_tables; ++j) m_onTable.push_back(wheelsetsOnTable(m_tables, j));
    for (int j = 0; j < plant.numTables(); ++j) m_platenMass.push_back(plant.tableParams(j).platenMass);
    m_axleWeight = plant.car.axleWeight(vbi.gravity);
    m_load = Eigen::VectorXd::Zero(m_bridge.numModes());
    m_axleLoad.assign(4, 0.0);
    m_target.assign(4, 0.0);
    m_signalNames = {"x_vehicle"};
    for (const char* q : {"F_I_", "y_axle_", "irregularity_"})
        for (int i = 1; i <= 4; ++i) m_signalNames.push_back(q + std::to_string(i));
    for (const std::string& name : midspanColumns(m_bridge.numSpans())) m_signalNames.push_back(name);
    m_signals.assign(m_signalNames.size(), 0.0);
    m_preview.resize(size_t(m_tables));
    m_previewStart.assign(size_t(m_tables), 0);
}

std::vector<std::pair<std::string, double>> CarSubstructure::signals() const {
    std::vector<std::pair<std::string, double>> s;
    for (size_t i = 0; i < m_signals.size(); ++i) s.push_back({m_signalNames[i], m_signals[i]});
    return s;
}

void CarSubstructure::signalValues(double* out, size_t n) const {
    std::copy(m_signals.begin(), m_signals.begin() + std::min(n, m_signals.size()), out);
}

double CarSubstructure::reference(long, double, const Measurement&) {
    throw std::logic_error("CarSubstructure: the car's tables take references() together");
}

void CarSubstructure::references(long, double t, const Measurement* y, double* xr) {
    // Each table's interface force, split over its axles (header comment).
    for (int j = 0; j < m_tables; ++j) {
        const double FL = y[j].F_actuator - m_platenMass[size_t(j)] * y[j].a_table;
        for (int i : m_onTable[size_t(j)])
            m_axleLoad[size_t(i)] = m_vbi.load == LoadKind::QuarterVehicle
                                        ? m_axleWeight + FL / double(m_onTable[size_t(j)].size())
                                        : m_axleWeight;
    }
    m_signals[0] = m_vbi.frontAt(t);
    for (int i = 0; i < 4; ++i) m_signals[size_t(1 + i)] = m_axleLoad[size_t(i)];
    for (int s = 0; s < m_bridge.numSpans(); ++s) m_signals[size_t(13 + s)] = m_bridge.midspanDeflection(s);
    const double tLoad = m_bridge.integrator() == BridgeIntegrator::ChenRicles ? t : t + 0.5 * m_Ts;
    m_load.setZero();
    for (int i = 0; i < 4; ++i)
        m_bridge.addModalLoad(m_axleLoad[size_t(i)], m_vbi.frontAt(tLoad) - m_vbi.axleOffsets[size_t(i)],
                              m_load);
    m_bridge.stepWithModalLoad(m_load);
    // The targets for t_k+1 under each axle, each table's the mean of its axles'.
    const double front = m_vbi.frontAt(t + m_Ts);
    for (int i = 0; i < 4; ++i) {
        const double x = front - m_vbi.axleOffsets[size_t(i)];
        const double z = m_irregularity.active() ? m_irregularity.at(x) : 0.0;
        m_target[size_t(i)] = -m_bridge.deflectionAt(x) + z;
        m_signals[size_t(5 + i)] = m_target[size_t(i)];
        m_signals[size_t(9 + i)] = z;
    }
    for (int j = 0; j < m_tables; ++j) {
        double sum = 0;
        for (int i : m_onTable[size_t(j)]) sum += m_target[size_t(i)];
        xr[j] = sum / double(m_onTable[size_t(j)].size());
    }
}

size_t CarSubstructure::previewKnownOf(size_t channel, double t, double* out, size_t n) const {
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
        const double front = m_vbi.frontAt(double(start + long(cache.size())) * m_Ts + m_Ts);
        double sum = 0;
        for (int i : on) sum += m_irregularity.at(front - m_vbi.axleOffsets[size_t(i)]);
        cache.push_back(sum / double(on.size()));
    }
    std::copy(cache.begin(), cache.begin() + long(n), out);
    return n;
}

}  // namespace vrths
