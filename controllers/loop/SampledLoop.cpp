#include "SampledLoop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "Interrupt.h"
#include "LoopStopRequest.h"

namespace vrths {

SensorModel::SensorModel(const SensorParams& params, unsigned long seed) : m_p(params), m_rng(seed) {}

void SensorModel::measure(const PlantSample& s, Measurement& y) {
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
}

SampledLoop::SampledLoop(Controller& controller, ReferenceSource& reference, const SensorParams& sensors,
                         unsigned long seed, std::vector<std::string> massNames)
    : m_controller(controller),
      m_reference(reference),
      m_sensorParams(sensors),
      m_seed(seed),
      m_sensors(sensors, seed),
      m_faults(FaultParams(), seed),
      m_massNames(std::move(massNames)) {
    // A controller that uses the preview of the reference's known part.
    if (auto* user = dynamic_cast<ReferencePreviewUser*>(&m_controller)) user->attachPreview(m_reference);
}

void SampledLoop::setFaults(const FaultParams& faults) {
    SensorParams scaled = m_sensorParams;
    scaled.displacementRms *= faults.noiseScale;
    scaled.accelerationRms *= faults.noiseScale;
    scaled.forceRms *= faults.noiseScale;
    m_sensors = SensorModel(scaled, m_seed);
    m_faults = FaultInjector(faults, m_seed);
}

void SampledLoop::makeColumns(const PlantSample& s) {
    if (s.x_masses.size() > m_massNames.size())
        throw std::logic_error("SampledLoop: more masses than mass names");
    std::vector<std::string> cols{"t",       "x_ref",  "x_table", "v_table",
                                  "a_table", "p_load", "u_cmd",   "F_actuator"};
    for (size_t i = 0; i < s.x_masses.size(); ++i) cols.push_back("x_" + m_massNames[i]);
    for (size_t i = 0; i < s.a_masses.size(); ++i) cols.push_back("a_" + m_massNames[i]);
    for (const char* c : {"x_table_meas", "a_table_meas", "F_actuator_meas"}) cols.push_back(c);
    for (size_t i = 0; i < s.a_masses.size(); ++i) cols.push_back("a_" + m_massNames[i] + "_meas");
    cols.push_back("valve_saturated");
    const std::vector<std::string> referenceSignals = m_reference.signalNames();
    m_referenceSignals = referenceSignals.size();
    cols.insert(cols.end(), referenceSignals.begin(), referenceSignals.end());
    for (const auto& sig : s.extras) cols.push_back(sig.first);
    const std::vector<std::string> controllerSignals = m_controller.signalNames();
    m_controllerSignals = controllerSignals.size();
    cols.insert(cols.end(), controllerSignals.begin(), controllerSignals.end());
    // Fault columns only when the fault is on (default files stay as they were).
    const FaultParams& f = m_faults.params();
    if (f.commandFaults()) cols.push_back("u_controller");
    if (f.dropProbability > 0) cols.push_back("dropped");
    if (f.overrunProbability > 0) cols.push_back("overrun");
    if (m_pacer) {
        const std::vector<std::string> pacerColumns = m_pacer->columnNames();
        m_pacerColumns = pacerColumns.size();
        cols.insert(cols.end(), pacerColumns.begin(), pacerColumns.end());
    }
    m_series = TimeSeries(cols);
    m_series.reserveRows(m_windowRows > 0 && !m_keepRows ? std::min(m_rowsHint, m_windowRows) : m_rowsHint);
    m_row.assign(cols.size(), 0.0);
    if (m_stream) m_stream->header(cols);
}

void SampledLoop::record(const PlantSample& s, const Measurement& y, double xr, double u) {
    if (m_series.columns().empty()) makeColumns(s);
    // The columns of makeColumns, in order; a sample whose layout differs
    // from the first one's (more masses, signals or extras) is a logic error.
    double* const row = m_row.data();
    double* v = row;
    for (double value : {s.t, xr, s.x_table, s.v_table, s.a_table, s.p_load, u, s.F_actuator}) *v++ = value;
    const auto put = [&](double value) {
        if (v == row + m_row.size())
            throw std::logic_error("SampledLoop: a sample has more values than columns");
        *v++ = value;
    };
    for (double value : s.x_masses) put(value);
    for (double value : s.a_masses) put(value);
    put(y.x_table);
    put(y.a_table);
    put(y.F_actuator);
    for (double value : y.a_masses) put(value);
    put(s.valveSaturated ? 1.0 : 0.0);
    const auto putSignals = [&](auto& source, size_t count) {
        if (size_t(row + m_row.size() - v) < count)
            throw std::logic_error("SampledLoop: a sample has more values than columns");
        source.signalValues(v, count);
        v += count;
    };
    putSignals(m_reference, m_referenceSignals);
    for (const auto& sig : s.extras) put(sig.second);
    putSignals(m_controller, m_controllerSignals);
    const FaultParams& f = m_faults.params();
    if (f.commandFaults()) put(m_controllerOutput);
    if (f.dropProbability > 0) put(m_faults.dropped() ? 1.0 : 0.0);
    if (f.overrunProbability > 0) put(m_faults.overran() ? 1.0 : 0.0);
    if (m_pacer) {
        if (size_t(row + m_row.size() - v) < m_pacerColumns)
            throw std::logic_error("SampledLoop: a sample has more values than columns");
        m_pacer->columnValues(v, m_pacerColumns);
        v += m_pacerColumns;
    }
    if (v != row + m_row.size())
        throw std::logic_error("SampledLoop: a sample has fewer values than columns");
    m_series.append(row);
    ++m_recorded;
    if (m_stream) m_stream->row(row, m_row.size());
    if (m_windowRows > 0 && m_series.rows() - m_windowFirst == m_windowRows) endWindows();
}

void SampledLoop::setWindows(size_t rows, bool keepRows, WindowCallback onWindow) {
    if (rows == 0) throw std::invalid_argument("SampledLoop::setWindows: a window needs rows");
    m_windowRows = rows;
    m_keepRows = keepRows;
    m_onWindow = std::move(onWindow);
}

void SampledLoop::endWindows() {
    const size_t count = m_series.rows() - m_windowFirst;
    if (m_windowRows == 0 || count == 0) return;
    m_onWindow(m_series, m_windowFirst, count);
    if (m_keepRows) {
        m_windowFirst = m_series.rows();
    } else {
        m_series.clearRows();
        m_windowFirst = 0;
    }
}

void SampledLoop::setStop(LoopStop stop) {
    if (!m_stop) m_stop = std::move(stop);
}

void SampledLoop::engineFailure(double t, const std::string& reason, const std::string& message) {
    LoopStop s;
    s.status = RunStatus::Interlock;
    s.reason = reason;
    s.sample = m_recorded - 1;
    s.time = t;
    s.message = reason + ": " + message;
    setStop(std::move(s));
}

double SampledLoop::onSample(long k, const PlantSample& s) {
    if (m_stop) return m_held;  // an engine that samples on after a stop gets the held command
    if (m_pacer) m_pacer->awaitSample(k);
    Measurement& y = m_measured;
    m_sensors.measure(s, y);
    m_faults.sense(y);
    if (m_faults.dropped()) ++m_droppedCount;
    if (s.valveSaturated) ++m_saturated;

    double xr = std::numeric_limits<double>::quiet_NaN();
    std::optional<LoopStop> stop;
    try {
        xr = m_reference.reference(k, s.t, y);
    } catch (const LoopStopRequest& e) {
        xr = e.reference();
        stop = e.stop();
    } catch (const std::exception& e) {
        stop = LoopStop{RunStatus::Interlock,
                        "reference.error",
                        "",
                        k,
                        s.t,
                        NAN,
                        NAN,
                        std::string("reference.error: ") + e.what()};
    }
    if (!stop) stop = m_interlock.check(k, s, xr, m_massNames);
    if (!stop && m_pacer) stop = m_pacer->check(k, s.t);
    if (!stop && m_interruptible && interruptSignal() != 0) {
        const std::string name = signalName(interruptSignal());
        stop = LoopStop{RunStatus::Interrupted,
                        name,
                        "",
                        k,
                        s.t,
                        NAN,
                        NAN,
                        std::string("interrupted by ") + name + " at t = " + std::to_string(s.t) + " s"};
    }

    double u = m_held;
    if (!stop) {
        if (m_faults.controllerRuns()) {
            double c = NAN;
            try {
                c = m_controller.update(xr, y);
            } catch (const std::exception& e) {
                stop = LoopStop{RunStatus::Interlock,
                                "controller.error",
                                "",
                                k,
                                s.t,
                                NAN,
                                NAN,
                                std::string("controller.error: ") + e.what()};
            }
            if (!stop && !std::isfinite(c)) {
                LoopStop n{RunStatus::Interlock, "numerical.non_finite", "u_cmd", k, s.t, c, NAN, ""};
                n.message = describeStop(n);
                stop = n;
            }
            if (!stop) {
                m_controllerOutput = c;
                m_faults.submit(c);
                if (m_faults.overran()) ++m_overrunCount;
            }
        }
        if (!stop) u = m_faults.applied();
    }
    // On a stop the previous command stays held: the interlock's action.
    record(s, y, xr, u);
    m_held = u;
    if (stop) setStop(std::move(*stop));
    if (progress) progress(k, s.t);
    return u;
}

}  // namespace vrths
