#pragma once
// RunRecording: a recorded run read back from its directory (timeseries.csv,
// metrics.json, config.ini) for animation and figures. The time series is
// interpolated linearly between samples; a run needs only timeseries.csv
// (metrics.json and config.ini give the controller name and the bridge
// geometry when present; a `standard/` subdirectory falls back on its
// parent's config.ini).

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "Scene.h"
#include "models/Specimen.h"
#include "models/TimeSeries.h"

namespace vrths {

/// A run's config.ini as "section.key" -> value ("key" before any section;
/// the lines of models/Ini.h, a key given twice: the last value). Throws
/// ConfigError when the file cannot be read or a line is invalid.
std::map<std::string, std::string> readIniFile(const std::string& path);

/// What stood on a recorded run's tables: config.ini's specimen (else the
/// car's columns x_carbody, theta_carbody, else the quarter vehicle's sprung
/// masses, x_<name> with a_<name>, else nothing) described by
/// describeSpecimen on the recorded tables (the car's lengths from
/// config.ini, else the default car's); the quarter vehicle's chain has the
/// recorded masses, named as recorded.
SpecimenDescription recordedSpecimen(const TimeSeries& series,
                                     const std::map<std::string, std::string>& config, int tables);

class RunRecording {
public:
    /// Loads DIR; throws ConfigError("run", dir, reason) when DIR has no
    /// readable timeseries.csv with t, x_ref and x_table.
    static RunRecording load(const std::string& dir);
    /// A recording from an in-memory series (tests, figures).
    RunRecording(TimeSeries series, std::string command, std::string controller, BridgeLayout bridge = {});

    const std::string& directory() const { return m_dir; }
    const std::string& command() const { return m_command; }        ///< chirp | vbi
    const std::string& controller() const { return m_controller; }  ///< e.g. drc, standard
    const TimeSeries& series() const { return m_series; }
    /// What stood on the tables, as recordedSpecimen describes it.
    const SpecimenDescription& specimen() const { return m_specimen; }
    bool hasBridge() const { return m_colXVehicle >= 0; }
    /// The recorded tables: 1 (x_ref, x_table) or the numbered ones
    /// (x_ref_j, x_table_j, j = 1 ..: the car's, on 1, 2 or 4 tables). With
    /// numbered tables, x_ref, x_table, y_ref and F_I are table 1's and the
    /// first axle's (x_ref_1, x_table_1, y_axle_1, F_I_1).
    int tables() const { return int(m_colTables.size()); }
    bool numberedTables() const { return m_numberedTables; }
    const BridgeLayout& bridge() const { return m_bridge; }
    /// metrics.json (an empty object when the run has none).
    const nlohmann::ordered_json& metrics() const { return m_metrics; }
    const std::map<std::string, std::string>& config() const { return m_config; }

    double startTime() const;  ///< first t [s]
    double endTime() const;    ///< last t [s]
    /// Column `name`, or an empty vector when the run has none.
    std::vector<double> column(const std::string& name) const;
    /// Column value linearly interpolated at t (clamped to the record).
    double valueAt(int column, double t) const;

    /// The scene at time t: values interpolated, the trace over the last
    /// `traceWindow` seconds and the wheel path up to t.
    SceneState stateAt(double t, double traceWindow = 2.0) const;

    /// max |x_ref_j|, |x_table_j| over the run and its tables [m].
    double maxTableDisplacement() const;
    /// max |x_<body>| over the specimen's bodies' bounces and the run [m]
    /// (0 for a bare table).
    double maxMassDisplacement() const;
    /// max midspan deflection over spans and time [m] (0 without a bridge).
    double maxMidspanDeflection() const;

private:
    RunRecording() = default;
    void indexColumns();
    /// The specimen from the columns and config.ini; its coordinates' columns.
    void describe();
    /// Row index k and weight w with t between t_k and t_k+1.
    void locate(double t, size_t& k, double& w) const;
    double interpolate(int column, size_t k, double w) const;

    std::string m_dir;
    std::string m_command;
    std::string m_controller;
    TimeSeries m_series;
    SpecimenDescription m_specimen;
    BridgeLayout m_bridge;
    nlohmann::ordered_json m_metrics = nlohmann::ordered_json::object();
    std::map<std::string, std::string> m_config;
    int m_colT = -1, m_colXRef = -1, m_colXTable = -1;
    std::vector<int> m_colTables, m_colRefs;  ///< x_table_j, x_ref_j (or x_table, x_ref)
    bool m_numberedTables = false;
    std::vector<int> m_colCoordinates;  ///< the specimen's q, -1 where not recorded
    int m_colXVehicle = -1, m_colYRef = -1, m_colFI = -1;
    std::vector<int> m_colAxleYRefs, m_colAxleForces;  ///< y_axle_i, F_I_i (numbered tables)
    std::vector<int> m_colMidspans;
};

}  // namespace vrths
