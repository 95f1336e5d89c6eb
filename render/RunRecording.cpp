#include "RunRecording.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "models/Config.h"
#include "models/Files.h"
#include "models/Ini.h"
#include "models/Json.h"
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

void RunRecording::indexColumns() {
    const TimeSeries& s = m_series;
    m_colT = s.column("t");
    m_colXRef = s.column("x_ref");
    m_colXTable = s.column("x_table");
    m_massNames.clear();
    m_colMasses.clear();
    m_colCarTables.clear();
    m_colCarRefs.clear();
    static const char* const carColumns[6] = {"x_carbody",     "theta_carbody", "x_bogie_1",
                                              "theta_bogie_1", "x_bogie_2",     "theta_bogie_2"};
    bool car = m_colXTable < 0;
    for (int i = 0; i < 6; ++i) car = car && (m_colCar[i] = s.column(carColumns[i])) >= 0;
    if (car) {
        for (int j = 1; s.column("x_table_" + std::to_string(j)) >= 0; ++j) {
            m_colCarTables.push_back(s.column("x_table_" + std::to_string(j)));
            m_colCarRefs.push_back(s.column("x_ref_" + std::to_string(j)));
        }
        if (m_colCarTables.empty() || *std::min_element(m_colCarRefs.begin(), m_colCarRefs.end()) < 0) {
            m_colCarTables.clear();
            m_colCarRefs.clear();
        } else {
            m_colXRef = m_colCarRefs[0];
            m_colXTable = m_colCarTables[0];
            m_colMasses = {m_colCar[0], m_colCar[2], m_colCar[4]};  // displacements of the bodies
            m_colXVehicle = s.column("x_vehicle");
            m_colYRef = s.column("y_axle_1");
            m_colFI = s.column("F_I_1");
            for (int i = 1; s.column("y_axle_" + std::to_string(i)) >= 0; ++i) {
                m_colAxleYRefs.push_back(s.column("y_axle_" + std::to_string(i)));
                m_colAxleForces.push_back(s.column("F_I_" + std::to_string(i)));
            }
        }
    }
    for (const auto& c : s.columns()) {
        if (carTables() > 0) break;  // the car's bodies are drawn as the car, not as a chain
        if (c.size() < 3 || c.compare(0, 2, "x_") != 0) continue;
        const std::string name = c.substr(2);
        const bool sensor = name.size() > 5 && name.compare(name.size() - 5, 5, "_meas") == 0;
        if (name == "table" || name == "ref" || sensor || s.column("a_" + name) < 0) continue;
        m_massNames.push_back(name);
        m_colMasses.push_back(s.column(c));
    }
    if (carTables() == 0) {
        m_colXVehicle = s.column("x_vehicle");
        m_colYRef = s.column("y_ref");
        m_colFI = s.column("F_I");
    }
    m_colMidspans.clear();
    for (int k = 1; s.column("midspan_" + std::to_string(k)) >= 0; ++k)
        m_colMidspans.push_back(s.column("midspan_" + std::to_string(k)));
    if (m_colYRef < 0 || m_colMidspans.empty()) m_colXVehicle = -1;  // not a usable bridge record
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
    if (carTables() > 0) {
        for (size_t j = 0; j < m_colCarTables.size(); ++j) {
            s.car.xTables.push_back(interpolate(m_colCarTables[j], k, w));
            s.car.xRefs.push_back(interpolate(m_colCarRefs[j], k, w));
        }
        s.car.xBody = interpolate(m_colCar[0], k, w);
        s.car.thetaBody = interpolate(m_colCar[1], k, w);
        for (int b = 0; b < 2; ++b) {
            s.car.xBogie[b] = interpolate(m_colCar[2 + 2 * b], k, w);
            s.car.thetaBogie[b] = interpolate(m_colCar[3 + 2 * b], k, w);
        }
    } else {
        for (int c : m_colMasses) s.xMasses.push_back(interpolate(c, k, w));
    }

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
    if (carTables() > 0) {
        std::vector<int> columns = m_colCarTables;
        columns.insert(columns.end(), m_colCarRefs.begin(), m_colCarRefs.end());
        return maxAbsOver(m_series, columns);
    }
    return maxAbsOver(m_series, {m_colXRef, m_colXTable});
}

double RunRecording::maxMassDisplacement() const { return maxAbsOver(m_series, m_colMasses); }

double RunRecording::maxMidspanDeflection() const { return maxAbsOver(m_series, m_colMidspans); }

}  // namespace vrths
