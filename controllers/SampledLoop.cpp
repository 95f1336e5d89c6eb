#include "SampledLoop.h"

#include <stdexcept>

namespace vrths {

SensorModel::SensorModel(const SensorParams& params, unsigned long seed) : m_p(params), m_rng(seed) {}

Measurement SensorModel::measure(const PlantSample& s) {
    Measurement y;
    y.t = s.t;
    y.x_table = s.x_table;
    y.a_table = s.a_table;
    y.F_actuator = s.F_actuator;
    y.a_masses = s.a_masses;
    if (m_p.noise) {
        y.x_table += m_p.displacementRms * m_normal(m_rng);
        y.a_table += m_p.accelerationRms * m_normal(m_rng);
        y.F_actuator += m_p.forceRms * m_normal(m_rng);
        for (double& a : y.a_masses) a += m_p.accelerationRms * m_normal(m_rng);
    }
    return y;
}

SampledLoop::SampledLoop(Controller& controller, ReferenceSource& reference,
                         const SensorParams& sensors, unsigned long seed,
                         std::vector<std::string> massNames)
    : m_controller(controller), m_reference(reference), m_sensors(sensors, seed),
      m_massNames(std::move(massNames)) {}

void SampledLoop::makeColumns(const PlantSample& s) {
    if (s.x_masses.size() > m_massNames.size())
        throw std::logic_error("SampledLoop: more masses than mass names");
    std::vector<std::string> cols{"t", "x_ref", "x_table", "v_table", "a_table",
                                  "p_load", "u_cmd", "F_actuator"};
    for (size_t i = 0; i < s.x_masses.size(); ++i) cols.push_back("x_" + m_massNames[i]);
    for (size_t i = 0; i < s.a_masses.size(); ++i) cols.push_back("a_" + m_massNames[i]);
    for (const char* c : {"x_table_meas", "a_table_meas", "F_actuator_meas"}) cols.push_back(c);
    for (size_t i = 0; i < s.a_masses.size(); ++i) cols.push_back("a_" + m_massNames[i] + "_meas");
    cols.push_back("valve_saturated");
    for (const auto& sig : m_reference.signals()) cols.push_back(sig.first);
    for (const auto& sig : s.extras) cols.push_back(sig.first);
    for (const auto& sig : m_controller.signals()) cols.push_back(sig.first);
    m_series = TimeSeries(cols);
}

double SampledLoop::onSample(long k, const PlantSample& s) {
    const Measurement y = m_sensors.measure(s);
    const double xr = m_reference.reference(k, s.t, y);
    const double u = m_controller.update(xr, y);
    if (m_series.columns().empty()) makeColumns(s);
    m_row.assign({s.t, xr, s.x_table, s.v_table, s.a_table, s.p_load, u, s.F_actuator});
    m_row.insert(m_row.end(), s.x_masses.begin(), s.x_masses.end());
    m_row.insert(m_row.end(), s.a_masses.begin(), s.a_masses.end());
    m_row.insert(m_row.end(), {y.x_table, y.a_table, y.F_actuator});
    m_row.insert(m_row.end(), y.a_masses.begin(), y.a_masses.end());
    m_row.push_back(s.valveSaturated ? 1.0 : 0.0);
    for (const auto& sig : m_reference.signals()) m_row.push_back(sig.second);
    for (const auto& sig : s.extras) m_row.push_back(sig.second);
    for (const auto& sig : m_controller.signals()) m_row.push_back(sig.second);
    m_series.append(m_row);
    if (s.valveSaturated) ++m_saturated;
    if (progress) progress(k, s.t);
    return u;
}

}  // namespace vrths
