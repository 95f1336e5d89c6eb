#include "SampledLoop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "Interrupt.h"
#include "LoopStopRequest.h"
#include "controllers/Names.h"
#include "models/Text.h"

namespace vrths {

SensorModel::SensorModel(const SensorParams& params, unsigned long seed) : m_p(params), m_rng(seed) {}

void SensorModel::addNoise(Measurement& y) {
    const double zx = m_normal(m_rng);
    const double za = m_normal(m_rng);
    // Drawn in both modes: the stream advances alike, so only F's noise
    // tells shared from independent.
    const double zF = m_normal(m_rng);
    y.x_table += m_p.displacementRms * zx;
    y.a_table += m_p.accelerationRms * za;
    y.F_actuator += m_p.forceRms * (m_p.streams == NoiseStreams::Shared ? zx : zF);
}

void SensorModel::measure(const PlantSample& s, Measurement& y) {
    y.t = s.t;
    y.x_table = s.table().x_table;
    y.a_table = s.table().a_table;
    y.F_actuator = s.table().F_actuator;
    y.a_masses = s.a_masses;
    if (m_p.noise) {
        addNoise(y);
        for (double& a : y.a_masses) a += m_p.accelerationRms * m_normal(m_rng);
    }
}

void SensorModel::measureTable(double t, const TableSample& s, Measurement& y) {
    y.t = t;
    y.x_table = s.x_table;
    y.a_table = s.a_table;
    y.F_actuator = s.F_actuator;
    y.a_masses.clear();
    if (m_p.noise) {
        addNoise(y);
    }
}

unsigned long tableSeed(unsigned long seed, size_t table) {
    // Table 1 keeps the run's own streams (the one-table plant's); the others
    // get seeds far from it and from each other (the golden-ratio increment).
    return seed + (unsigned long)table * 0x9e3779b97f4a7c15ULL;
}

SampledLoop::SampledLoop(Controller& controller, ReferenceSource& reference, const SensorParams& sensors,
                         unsigned long seed, std::vector<std::string> massNames)
    : SampledLoop(std::make_unique<DecentralizedController>(controller), reference, sensors, seed,
                  LoopColumns::quarter(massNames)) {}

SampledLoop::SampledLoop(std::unique_ptr<DecentralizedController> single, ReferenceSource& reference,
                         const SensorParams& sensors, unsigned long seed, LoopColumns specimen)
    : SampledLoop(*single, reference, sensors, seed, std::move(specimen)) {
    m_single = std::move(single);
}

SampledLoop::SampledLoop(MultiChannelController& controller, ReferenceSource& reference,
                         const SensorParams& sensors, unsigned long seed, LoopColumns specimen)
    : m_controller(controller),
      m_reference(reference),
      m_tables(controller.channels()),
      m_sensorParams(sensors),
      m_seed(seed),
      m_columns(std::move(specimen)),
      m_quarter(!m_columns.numbered) {
    if (m_tables == 0 || reference.channels() != m_tables)
        throw std::logic_error("SampledLoop: the controller's and the reference's tables differ");
    if (m_quarter && m_tables != 1) throw std::logic_error("SampledLoop: the one-table layout has one table");
    // A controller that uses the preview of the reference's known part gets it here.
    for (size_t j = 0; j < m_tables; ++j) {
        m_sensors.emplace_back(sensors, tableSeed(seed, j));
        m_faults.emplace_back(FaultParams(), tableSeed(seed, j));
    }
    m_measured.resize(m_tables);
    m_xref.assign(m_tables, 0.0);
    m_output.assign(m_tables, 0.0);
    m_update.assign(m_tables, 0.0);
    m_held.assign(m_tables, 0.0);
    m_controller.attachReference(m_reference);
}

void SampledLoop::setFaults(const FaultParams& faults) {
    SensorParams scaled = m_sensorParams;
    scaled.displacementRms *= faults.noiseScale;
    scaled.accelerationRms *= faults.noiseScale;
    scaled.forceRms *= faults.noiseScale;
    for (size_t j = 0; j < m_tables; ++j) {
        m_sensors[j] = SensorModel(scaled, tableSeed(m_seed, j));
        m_faults[j] = FaultInjector(faults, tableSeed(m_seed, j));
    }
}

namespace {

/// t and every column up to valve_saturated (loopOwnColumns).
std::vector<std::string> headColumns(const LoopColumns& c, size_t tables, size_t xMasses, size_t aMasses,
                                     bool quarter) {
    std::vector<std::string> cols{"t"};
    const auto perTable = [&](const char* q) {
        for (size_t j = 0; j < tables; ++j) cols.push_back(c.table(q, j));
    };
    for (const char* q : {"x_ref", "x_table", "v_table", "a_table", "p_load", "u_cmd", "F_actuator"})
        perTable(q);
    for (size_t i = 0; i < xMasses; ++i) cols.push_back(c.displacements[i]);
    for (size_t i = 0; i < aMasses; ++i) cols.push_back(c.accelerations[i]);
    for (const char* q : {"x_table_meas", "a_table_meas", "F_actuator_meas"}) perTable(q);
    if (quarter)
        for (size_t i = 0; i < aMasses; ++i) cols.push_back(c.accelerations[i] + "_meas");
    perTable("valve_saturated");
    return cols;
}

/// The fault columns, only when the fault is on (default files stay as they were).
void appendFaultColumns(std::vector<std::string>& cols, const LoopColumns& c, size_t tables,
                        const FaultParams& f) {
    const auto perTable = [&](const char* q) {
        for (size_t j = 0; j < tables; ++j) cols.push_back(c.table(q, j));
    };
    if (f.commandFaults()) perTable("u_controller");
    if (f.dropProbability > 0) perTable("dropped");
    if (f.overrunProbability > 0) perTable("overrun");
}

}  // namespace

std::vector<std::string> loopOwnColumns(const LoopColumns& columns, size_t tables, size_t masses,
                                        bool quarter, const FaultParams& faults) {
    if (masses > columns.displacements.size() || masses > columns.accelerations.size())
        throw std::logic_error("loopOwnColumns: more masses than mass names");
    std::vector<std::string> cols = headColumns(columns, tables, masses, masses, quarter);
    appendFaultColumns(cols, columns, tables, faults);
    return cols;
}

void checkSignalNames(const std::vector<std::string>& signals, const std::vector<std::string>& recorded,
                      const std::string& owner) {
    std::set<std::string> seen;
    for (const std::string& name : signals) {
        const std::string which = owner + " signal '" + oneLine(name, kQuoteChars) + "'";
        if (!isRegisteredName(name, true))
            throw ConfigError(which + ": a signal's name must be 1-" + std::to_string(kMaxRegisteredName) +
                              " characters of A-Z a-z 0-9 _ - (words joined by '.'): it becomes a "
                              "time-series column (no comma, quote, blank or line break)");
        if (std::find(recorded.begin(), recorded.end(), name) != recorded.end())
            throw ConfigError(which + " is a column the run records already: rename the signal");
        if (!seen.insert(name).second) throw ConfigError(which + " is reported twice");
    }
}

void SampledLoop::makeColumns(const PlantSample& s) {
    if (s.x_masses.size() > m_columns.displacements.size() ||
        s.a_masses.size() > m_columns.accelerations.size())
        throw std::logic_error("SampledLoop: more masses than mass names");
    if (s.numTables() != m_tables)
        throw std::logic_error("SampledLoop: the plant's tables differ from the loop's");
    std::vector<std::string> cols =
        headColumns(m_columns, m_tables, s.x_masses.size(), s.a_masses.size(), m_quarter);
    const std::vector<std::string> referenceSignals = m_reference.signalNames();
    const size_t referenceAt = cols.size();
    cols.insert(cols.end(), referenceSignals.begin(), referenceSignals.end());
    for (const auto& sig : s.extras) cols.push_back(sig.first);
    const std::vector<std::string> controllerSignals = m_controller.signalNames();
    const size_t controllerAt = cols.size();
    cols.insert(cols.end(), controllerSignals.begin(), controllerSignals.end());
    appendFaultColumns(cols, m_columns, m_tables, m_faults[0].params());
    if (m_pacer) {
        const std::vector<std::string> pacerColumns = m_pacer->columnNames();
        m_pacerColumns = pacerColumns.size();
        cols.insert(cols.end(), pacerColumns.begin(), pacerColumns.end());
    }
    // A signal named like another column (or with a comma) would break the
    // CSV and every reader of it: refused before the header is written. Each
    // source's against the loop's own columns first, then the controller's
    // against the reference's (an outside controller beside the substructure).
    const auto without = [&cols](size_t first, size_t count, size_t first2, size_t count2) {
        std::vector<std::string> others;
        for (size_t i = 0; i < cols.size(); ++i)
            if (!(i >= first && i < first + count) && !(i >= first2 && i < first2 + count2))
                others.push_back(cols[i]);
        return others;
    };
    checkSignalNames(referenceSignals,
                     without(referenceAt, referenceSignals.size(), controllerAt, controllerSignals.size()),
                     "reference");
    checkSignalNames(controllerSignals,
                     without(referenceAt, referenceSignals.size(), controllerAt, controllerSignals.size()),
                     "controller");
    for (const std::string& name : controllerSignals)
        if (std::find(referenceSignals.begin(), referenceSignals.end(), name) != referenceSignals.end())
            throw ConfigError("controller signal '" + oneLine(name, kQuoteChars) +
                              "' is also a signal of the reference source: rename the signal");
    m_referenceSignals = referenceSignals.size();
    m_controllerSignals = controllerSignals.size();
    m_series = TimeSeries(cols);
    m_series.reserveRows(m_windowRows > 0 && !m_keepRows ? std::min(m_rowsHint, m_windowRows) : m_rowsHint);
    m_row.assign(cols.size(), 0.0);
    if (m_stream) m_stream->header(cols);
}

void SampledLoop::record(const PlantSample& s) {
    if (m_series.columns().empty()) makeColumns(s);
    // The columns of makeColumns, in order; a sample whose layout differs
    // from the first one's (more masses, signals or extras) is a logic error.
    double* const row = m_row.data();
    double* v = row;
    const auto put = [&](double value) {
        if (v == row + m_row.size())
            throw std::logic_error("SampledLoop: a sample has more values than columns");
        *v++ = value;
    };
    put(s.t);
    const size_t N = m_tables;
    for (size_t j = 0; j < N; ++j) put(m_xref[j]);
    for (size_t j = 0; j < N; ++j) put(s.table(j).x_table);
    for (size_t j = 0; j < N; ++j) put(s.table(j).v_table);
    for (size_t j = 0; j < N; ++j) put(s.table(j).a_table);
    for (size_t j = 0; j < N; ++j) put(s.table(j).p_load);
    for (size_t j = 0; j < N; ++j) put(m_held[j]);
    for (size_t j = 0; j < N; ++j) put(s.table(j).F_actuator);
    for (double value : s.x_masses) put(value);
    for (double value : s.a_masses) put(value);
    for (size_t j = 0; j < N; ++j) put(m_measured[j].x_table);
    for (size_t j = 0; j < N; ++j) put(m_measured[j].a_table);
    for (size_t j = 0; j < N; ++j) put(m_measured[j].F_actuator);
    if (m_quarter)
        for (double value : m_measured[0].a_masses) put(value);
    for (size_t j = 0; j < N; ++j) put(s.table(j).valveSaturated ? 1.0 : 0.0);
    const auto putSignals = [&](auto& source, size_t count) {
        if (size_t(row + m_row.size() - v) < count)
            throw std::logic_error("SampledLoop: a sample has more values than columns");
        source.signalValues(v, count);
        v += count;
    };
    putSignals(m_reference, m_referenceSignals);
    for (const auto& sig : s.extras) put(sig.second);
    putSignals(m_controller, m_controllerSignals);
    const FaultParams& f = m_faults[0].params();
    if (f.commandFaults())
        for (size_t j = 0; j < N; ++j) put(m_output[j]);
    if (f.dropProbability > 0)
        for (size_t j = 0; j < N; ++j) put(m_faults[j].dropped() ? 1.0 : 0.0);
    if (f.overrunProbability > 0)
        for (size_t j = 0; j < N; ++j) put(m_faults[j].overran() ? 1.0 : 0.0);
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
    char at[48];
    std::snprintf(at, sizeof at, " at t = %.4f s", t);
    const size_t end = message.find_last_not_of(" \t");  // an integrator's text may end in blanks
    s.message = reason + ": " + message.substr(0, end == std::string::npos ? 0 : end + 1) + at;
    setStop(std::move(s));
}

double SampledLoop::onSample(long k, const PlantSample& s) {
    if (m_stop) return m_held[0];  // an engine that samples on after a stop gets the held commands
    if (m_pacer) m_pacer->awaitSample(k);
    const size_t N = m_tables;
    bool dropped = false;
    for (size_t j = 0; j < N; ++j) {
        Measurement& y = m_measured[j];
        if (m_quarter)
            m_sensors[0].measure(s, y);
        else
            m_sensors[j].measureTable(s.t, s.table(j), y);
        m_faults[j].sense(y);
        dropped = dropped || m_faults[j].dropped();
    }
    if (dropped) ++m_droppedCount;
    if (std::any_of(s.tables.begin(), s.tables.end(), [](const TableSample& t) { return t.valveSaturated; }))
        ++m_saturated;

    std::fill(m_xref.begin(), m_xref.end(), std::numeric_limits<double>::quiet_NaN());
    std::optional<LoopStop> stop;
    try {
        m_reference.references(k, s.t, m_measured.data(), m_xref.data());
    } catch (const LoopStopRequest& e) {
        std::fill(m_xref.begin(), m_xref.end(), e.reference());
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
    if (!stop) stop = m_interlock.check(k, s, m_xref.data(), m_columns);
    if (!stop && m_pacer) stop = m_pacer->check(k, s.t);
    if (!stop && interruptSignal() != 0) {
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

    // On a stop the previous commands stay held: the interlock's action.
    if (!stop) {
        bool runs = true;
        for (size_t j = 0; j < N; ++j) runs = m_faults[j].controllerRuns() && runs;
        if (runs) {
            std::vector<double>& out = m_update;
            std::fill(out.begin(), out.end(), NAN);
            try {
                m_controller.update(m_xref.data(), m_measured.data(), out.data());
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
            for (size_t j = 0; j < N && !stop; ++j)
                if (!std::isfinite(out[j])) {
                    LoopStop n{RunStatus::Interlock,
                               "numerical.non_finite",
                               m_columns.table("u_cmd", j),
                               k,
                               s.t,
                               out[j],
                               NAN,
                               ""};
                    n.message = describeStop(n);
                    stop = n;
                }
            if (!stop) {
                // One computer runs every table's law: an overrun delays the
                // commands of every table alike (one draw, table 1's stream).
                const bool late = m_faults[0].drawsOverrun();
                for (size_t j = 0; j < N; ++j) {
                    m_output[j] = out[j];
                    m_faults[j].submit(out[j], late);
                }
                if (late) ++m_overrunCount;
            }
        }
        if (!stop)
            for (size_t j = 0; j < N; ++j) m_held[j] = m_faults[j].applied();
    }
    if (m_series.columns().empty()) {
        try {
            makeColumns(s);
        } catch (const ConfigError& e) {
            // Nothing is recorded: the run ends before its first row, and
            // the caller raises the refusal (refusal()).
            m_refusal = std::current_exception();
            setStop(LoopStop{RunStatus::BadInput, "signals", "", k, s.t, NAN, NAN, e.what()});
            return m_held[0];
        }
    }
    record(s);
    if (stop) setStop(std::move(*stop));
    if (progress) progress(k, s.t);
    return m_held[0];
}

}  // namespace vrths
