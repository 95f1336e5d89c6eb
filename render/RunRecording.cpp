#include "RunRecording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "models/Config.h"
#include "models/Files.h"
#include "models/Ini.h"
#include "models/Json.h"
#include "models/Numbers.h"
#include "models/Parameters.h"
#include "models/Text.h"

namespace fs = std::filesystem;

namespace vrths {

// ---------------------------------------------------------------- geometry

double BridgeLayout::spanStart(size_t i) const {
    double x = 0;
    for (size_t k = 0; k < i && k < spans.size(); ++k) x += spans[k] + gap;
    return x;
}

double BridgeLayout::totalLength() const {
    return spans.empty() ? 0.0 : spanStart(spans.size() - 1) + spans.back();
}

// ------------------------------------------------------------- file readers

std::map<std::string, std::string> readIniFile(const std::string& path) {
    std::map<std::string, std::string> out;
    for (const IniLine& l : readIniLines(readFile(path, "config"), path))
        if (!l.isSection()) out[l.section.empty() ? l.key : l.section + "." + l.key] = l.value;
    return out;
}

// ------------------------------------------------------------ RunRecording

RunRecording::RunRecording(TimeSeries series, std::string command, std::string controller,
                           BridgeLayout bridge)
    : m_command(std::move(command)),
      m_controller(std::move(controller)),
      m_series(std::move(series)),
      m_bridge(std::move(bridge)) {
    indexColumns();
    if (m_colT < 0 || m_colXRef < 0 || m_colXTable < 0 || m_series.rows() == 0)
        throw std::invalid_argument("RunRecording: the series needs rows and columns t, x_ref, x_table");
}

RunRecording RunRecording::load(const std::string& dir) {
    if (dir.empty() || !fs::is_directory(dir)) throw ConfigError("run", dir, "no such run directory");
    const std::string csv = dir + "/timeseries.csv";
    if (!fs::exists(csv)) throw ConfigError("run", dir, "the directory has no timeseries.csv");
    RunRecording r;
    r.m_dir = dir;
    try {
        r.m_series = TimeSeries::readCsv(csv);
    } catch (const std::exception& e) {
        throw ConfigError("run", dir, "cannot read timeseries.csv: " + oneLine(e.what(), 2 * kQuoteChars));
    }
    r.indexColumns();
    if (r.m_colT < 0 || r.m_colXRef < 0 || r.m_colXTable < 0)
        throw ConfigError("run", dir, "timeseries.csv lacks one of the columns t, x_ref, x_table");
    if (r.m_series.rows() == 0) throw ConfigError("run", dir, "timeseries.csv has no samples");

    // metrics.json and config.ini are optional (a standard/ subdirectory of
    // --compare-standard has only the series; its geometry is its parent's).
    fs::path normal = fs::path(dir).lexically_normal();
    if (normal.filename().empty()) normal = normal.parent_path();  // trailing '/'
    const bool standardDir = normal.filename() == "standard";
    try {
        if (fs::exists(dir + "/metrics.json")) r.m_metrics = readJsonFile(dir + "/metrics.json");
        fs::path ini = normal / "config.ini";
        if (!fs::exists(ini) && standardDir) ini = normal.parent_path() / "config.ini";
        if (fs::exists(ini)) r.m_config = readIniFile(ini.string());
    } catch (const std::exception& e) {
        throw ConfigError("run", dir, oneLine(e.what(), 2 * kQuoteChars));
    }
    try {
        r.describe();  // with config.ini's specimen and lengths
    } catch (const std::exception& e) {
        throw ConfigError("run", dir, "bad specimen in config.ini: " + oneLine(e.what(), 2 * kQuoteChars));
    }
    if (r.m_metrics.contains("controller") && r.m_metrics.at("controller").is_string())
        r.m_controller = r.m_metrics.at("controller").get<std::string>();
    else if (standardDir)
        r.m_controller = "standard";
    else if (r.m_config.count("controller"))
        r.m_controller = r.m_config.at("controller");
    else
        r.m_controller = "unknown";
    if (r.m_metrics.contains("command") && r.m_metrics.at("command").is_string())
        r.m_command = r.m_metrics.at("command").get<std::string>();
    else
        r.m_command = r.hasBridge() ? "vbi" : "chirp";
    if (r.hasBridge()) {
        try {
            r.m_bridge.spans =
                parseRealList("bridge.spans",
                              r.m_config.count("bridge.spans") ? r.m_config.at("bridge.spans") : "66,66,66");
            r.m_bridge.gap =
                r.m_config.count("bridge.gap") ? parseReal("bridge.gap", r.m_config.at("bridge.gap")) : 0.1;
        } catch (const std::exception& e) {
            throw ConfigError("run", dir,
                              "bad [bridge] geometry in config.ini: " + oneLine(e.what(), 2 * kQuoteChars));
        }
        if (r.m_bridge.spans.size() != r.m_colMidspans.size())
            throw ConfigError("run", dir,
                              "config.ini has " + std::to_string(r.m_bridge.spans.size()) +
                                  " span(s) but timeseries.csv has " +
                                  std::to_string(r.m_colMidspans.size()) + " midspan column(s)");
    }
    return r;
}

namespace {

/// The quarter vehicle's sprung masses in the header: x_<name> with a_<name>,
/// not a table's column nor a sensor's, wheel set upward.
std::vector<std::string> recordedMasses(const TimeSeries& s) {
    std::vector<std::string> names;
    for (const auto& c : s.columns()) {
        if (c.size() < 3 || c.compare(0, 2, "x_") != 0) continue;
        const std::string name = c.substr(2);
        const bool sensor = name.size() > 5 && name.compare(name.size() - 5, 5, "_meas") == 0;
        const bool table =
            name == "table" || name == "ref" || name.rfind("table_", 0) == 0 || name.rfind("ref_", 0) == 0;
        if (table || sensor || s.column("a_" + name) < 0) continue;
        names.push_back(name);
    }
    return names;
}

SpecimenKind recordedKind(const TimeSeries& s, const std::map<std::string, std::string>& config) {
    if (config.count("specimen")) {
        for (const auto& n : kSpecimenNames)
            if (config.at("specimen") == n.name) return n.value;
    }
    if (s.column("x_carbody") >= 0 && s.column("theta_carbody") >= 0) return SpecimenKind::Car;
    return recordedMasses(s).empty() ? SpecimenKind::Off : SpecimenKind::Quarter;
}

}  // namespace

SpecimenDescription recordedSpecimen(const TimeSeries& series,
                                     const std::map<std::string, std::string>& config, int tables) {
    PlantParams plant;
    plant.specimen = recordedKind(series, config);
    if (plant.specimen == SpecimenKind::Car) {
        if (tables != 1 && tables != 2 && tables != 4)
            return SpecimenDescription{};  // not drawable as the car
        plant.tables = tables;
        const auto length = [&](const char* key, double fallback) {
            return config.count(key) ? parseReal(key, config.at(key)) : fallback;
        };
        plant.car.halfBogieSpacing = length("car.half_bogie_spacing", plant.car.halfBogieSpacing);
        plant.car.halfWheelbase = length("car.half_wheelbase", plant.car.halfWheelbase);
        return describeSpecimen(plant);
    }
    if (plant.specimen == SpecimenKind::Quarter) {
        const std::vector<std::string> names = recordedMasses(series);
        VehicleParams& v = plant.vehicle;
        v.masses.resize(names.size(), v.masses.back());
        v.stiffnesses.resize(names.size(), v.stiffnesses.back());
        v.dampings.resize(names.size(), v.dampings.back());
        SpecimenDescription d = describeSpecimen(plant);
        for (size_t b = 0; b < names.size(); ++b) d.bodies[b].name = names[b];
        return d;
    }
    return describeSpecimen(plant);
}

void RunRecording::indexColumns() {
    const TimeSeries& s = m_series;
    m_colT = s.column("t");
    m_colTables.clear();
    m_colRefs.clear();
    m_numberedTables = s.column("x_table") < 0;
    if (!m_numberedTables) {
        m_colTables = {s.column("x_table")};
        m_colRefs = {s.column("x_ref")};
    } else {
        for (int j = 1;
             s.column("x_table_" + std::to_string(j)) >= 0 && s.column("x_ref_" + std::to_string(j)) >= 0;
             ++j) {
            m_colTables.push_back(s.column("x_table_" + std::to_string(j)));
            m_colRefs.push_back(s.column("x_ref_" + std::to_string(j)));
        }
    }
    m_colXRef = m_colRefs.empty() ? -1 : m_colRefs[0];
    m_colXTable = m_colTables.empty() ? -1 : m_colTables[0];
    m_colAxleYRefs.clear();
    m_colAxleForces.clear();
    m_colXVehicle = s.column("x_vehicle");
    if (m_numberedTables) {  // each axle's own columns (the car's)
        m_colYRef = s.column("y_axle_1");
        m_colFI = s.column("F_I_1");
        for (int i = 1; s.column("y_axle_" + std::to_string(i)) >= 0; ++i) {
            m_colAxleYRefs.push_back(s.column("y_axle_" + std::to_string(i)));
            m_colAxleForces.push_back(s.column("F_I_" + std::to_string(i)));
        }
    } else {
        m_colYRef = s.column("y_ref");
        m_colFI = s.column("F_I");
    }
    m_colMidspans.clear();
    for (int k = 1; s.column("midspan_" + std::to_string(k)) >= 0; ++k)
        m_colMidspans.push_back(s.column("midspan_" + std::to_string(k)));
    if (m_colYRef < 0 || m_colMidspans.empty()) m_colXVehicle = -1;  // not a usable bridge record
    describe();
}

void RunRecording::describe() {
    m_specimen = recordedSpecimen(m_series, m_config, tables());
    m_colCoordinates.clear();
    for (const std::string& name : m_specimen.coordinateNames())
        m_colCoordinates.push_back(m_series.column(name));
}

double RunRecording::startTime() const { return m_series.at(0, m_colT); }
double RunRecording::endTime() const { return m_series.at(m_series.rows() - 1, m_colT); }

std::vector<double> RunRecording::column(const std::string& name) const {
    return m_series.column(name) >= 0 ? m_series.get(name) : std::vector<double>{};
}

void RunRecording::locate(double t, size_t& k, double& w) const {
    const size_t n = m_series.rows();
    if (n < 2 || t <= startTime()) {
        k = 0;
        w = 0;
        return;
    }
    if (t >= endTime()) {
        k = n - 2;
        w = 1;
        return;
    }
    // Samples are nearly uniform: guess, then correct by bisection.
    size_t lo = 0, hi = n - 1;  // invariant t_lo <= t < t_hi
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (m_series.at(mid, m_colT) <= t)
            lo = mid;
        else
            hi = mid;
    }
    k = lo;
    const double t0 = m_series.at(lo, m_colT), t1 = m_series.at(hi, m_colT);
    w = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
}

double RunRecording::interpolate(int column, size_t k, double w) const {
    const double a = m_series.at(k, column);
    if (w == 0 || k + 1 >= m_series.rows()) return a;
    return a + w * (m_series.at(k + 1, column) - a);
}

double RunRecording::valueAt(int column, double t) const {
    size_t k;
    double w;
    locate(t, k, w);
    return interpolate(column, k, w);
}

SceneState RunRecording::stateAt(double t, double traceWindow) const {
    size_t k;
    double w;
    locate(t, k, w);
    SceneState s;
    s.t = t;
    s.xRef = interpolate(m_colXRef, k, w);
    s.xTable = interpolate(m_colXTable, k, w);
    for (size_t j = 0; j < m_colTables.size(); ++j) {
        s.xTables.push_back(interpolate(m_colTables[j], k, w));
        s.xRefs.push_back(interpolate(m_colRefs[j], k, w));
    }
    for (int c : m_colCoordinates) s.coordinates.push_back(c >= 0 ? interpolate(c, k, w) : 0.0);

    // Trace: at most ~400 points over [t - window, t].
    const double t0 = std::max(startTime(), t - traceWindow);
    const int points = 400;
    if (t > t0)
        for (int i = 0; i <= points; ++i) {
            const double ti = t0 + (t - t0) * i / points;
            s.trace.push_back({ti, valueAt(m_colXRef, ti), valueAt(m_colXTable, ti)});
        }
    if (hasBridge()) {
        s.xVehicle = interpolate(m_colXVehicle, k, w);
        s.yRef = interpolate(m_colYRef, k, w);
        s.contactForce = m_colFI >= 0 ? interpolate(m_colFI, k, w) : 0.0;
        for (int c : m_colMidspans) s.midspans.push_back(interpolate(c, k, w));
        for (size_t i = 0; i < m_colAxleYRefs.size(); ++i) {
            s.axleYRefs.push_back(interpolate(m_colAxleYRefs[i], k, w));
            s.axleForces.push_back(m_colAxleForces[i] >= 0 ? interpolate(m_colAxleForces[i], k, w) : 0.0);
        }
        // Wheel path: every sample up to t, thinned to at most ~1000 points.
        const size_t stride = std::max<size_t>(1, m_series.rows() / 1000);
        for (size_t r = 0; r <= k; r += stride)
            s.wheelPath.push_back({m_series.at(r, m_colXVehicle), m_series.at(r, m_colYRef)});
        s.wheelPath.push_back({s.xVehicle, s.yRef});
    }
    return s;
}

namespace {

double maxAbsOver(const TimeSeries& s, const std::vector<int>& columns) {
    double m = 0;
    for (size_t r = 0; r < s.rows(); ++r)
        for (int c : columns) m = std::max(m, std::abs(s.at(r, c)));
    return m;
}

}  // namespace

double RunRecording::maxTableDisplacement() const {
    std::vector<int> columns = m_colTables;
    columns.insert(columns.end(), m_colRefs.begin(), m_colRefs.end());
    return maxAbsOver(m_series, columns);
}

double RunRecording::maxMassDisplacement() const {
    std::vector<int> bounces;
    for (int b = 0; b < m_specimen.numBodies(); ++b) {
        const int c = m_colCoordinates[size_t(m_specimen.bounceIndex(b))];
        if (c >= 0) bounces.push_back(c);
    }
    return maxAbsOver(m_series, bounces);
}

double RunRecording::maxMidspanDeflection() const { return maxAbsOver(m_series, m_colMidspans); }

}  // namespace vrths
