#include "SeismicData.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/Files.h"
#include "models/Json.h"
#include "models/Numbers.h"
#include "models/Text.h"

namespace vrths {

namespace {

const std::vector<std::pair<std::string, std::string>>& recordFiles() {
    static const std::vector<std::pair<std::string, std::string>> files = {
        {"el-centro", "el_centro.csv"}, {"kobe", "kobe.csv"}, {"morgan-hill", "morgan_hill.csv"}};
    return files;
}

Eigen::MatrixXd squareMatrix(const nlohmann::ordered_json& j, const char* name, const std::string& key,
                             const std::string& value) {
    const std::string what = std::string("\"") + name + "\"";
    if (!j.contains(name) || !j[name].is_array() || j[name].empty())
        throw ConfigError(key, value, what + " must be a non-empty array of rows");
    const auto& rows = j[name];
    const Eigen::Index n = Eigen::Index(rows.size());
    Eigen::MatrixXd m(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto& row = rows[size_t(i)];
        if (!row.is_array() || Eigen::Index(row.size()) != n)
            throw ConfigError(key, value,
                              what + " must be square (" + std::to_string(n) + " rows of " +
                                  std::to_string(n) + " numbers)");
        for (Eigen::Index c = 0; c < n; ++c) {
            const auto& e = row[size_t(c)];
            if (!e.is_number() || !std::isfinite(e.get<double>()))
                throw ConfigError(key, value, what + " must hold finite numbers only");
            m(i, c) = e.get<double>();
        }
    }
    return m;
}

FrameMatrices frameOfJson(const nlohmann::ordered_json& j, const std::string& key, const std::string& value) {
    if (!j.is_object()) throw ConfigError(key, value, "a frame must be a JSON object with M, K and C");
    FrameMatrices f{squareMatrix(j, "M", key, value),
                    squareMatrix(j, "K", key, value),
                    squareMatrix(j, "C", key, value),
                    {}};
    if (f.K.rows() != f.M.rows() || f.C.rows() != f.M.rows())
        throw ConfigError(key, value, "M, K and C must have the same size");
    if (!(f.M(0, 0) > 0)) throw ConfigError(key, value, "M's (1,1) entry (floor 1's mass) must be positive");
    if (j.contains("zetas"))
        for (const auto& z : j["zetas"]) f.zetas.push_back(z.get<double>());
    return f;
}

}  // namespace

double PhysicalPart::damping() const { return 2 * dampingRatio * std::sqrt(stiffness * mass); }

FramePartition partitionFrame(const FrameMatrices& frame, const PhysicalPart& part) {
    const Eigen::Index n = frame.M.rows();
    FramePartition p;
    p.whole = frame;
    p.experimental.M = p.experimental.K = p.experimental.C = Eigen::MatrixXd::Zero(n, n);
    p.experimental.M(0, 0) = part.mass;
    p.experimental.K(0, 0) = part.stiffness;
    p.experimental.C(0, 0) = part.damping();
    p.numerical = {frame.M - p.experimental.M, frame.K - p.experimental.K, frame.C - p.experimental.C, {}};
    return p;
}

std::string_view shippedBenchmarkFile(std::string_view name) {
    for (const auto& [file, text] : shippedBenchmarkFiles())
        if (file == name) return text;
    throw std::logic_error("no shipped benchmark file " + std::string(name));
}

FrameMatrices benchmarkFrame(int partitionCase) {
    static const nlohmann::ordered_json cases =
        parseJson(std::string(shippedBenchmarkFile("partitions.json")), "partitions.json")["cases"];
    const std::string name = std::to_string(partitionCase);
    if (!cases.contains(name)) throw ConfigError("seismic.partition", name, "expected 1, 2, 3, 4 or file");
    return frameOfJson(cases[name], "seismic.partition", name);
}

FrameMatrices parseFrameJson(const std::string& text, const std::string& key, const std::string& value) {
    nlohmann::ordered_json j;
    try {
        j = parseJson(text, "JSON");
    } catch (const std::runtime_error& e) {
        throw ConfigError(key, value, oneLine(e.what(), 100));  // clipped: the line names the file already
    }
    try {
        return frameOfJson(j, key, value);
    } catch (const nlohmann::json::exception&) {
        throw ConfigError(key, value, "\"zetas\" must be an array of numbers");
    }
}

double GroundMotion::at(double time) const {
    if (t.empty() || time < t.front() || time > t.back()) return 0.0;
    const size_t i = size_t(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    if (i >= t.size()) return a.back();  // time == t.back()
    const double w = (time - t[i - 1]) / (t[i] - t[i - 1]);
    return a[i - 1] + w * (a[i] - a[i - 1]);
}

GroundMotion GroundMotion::scaled(double factor) const {
    GroundMotion g = *this;
    for (double& v : g.a) v *= factor;
    return g;
}

const std::vector<std::string>& benchmarkRecordNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& r : recordFiles()) n.push_back(r.first);
        return n;
    }();
    return names;
}

GroundMotion benchmarkRecord(const std::string& name) {
    for (const auto& [record, file] : recordFiles())
        if (record == name)
            return parseRecordCsv(std::string(shippedBenchmarkFile(file)), "seismic.record", name);
    throw ConfigError("seismic.record", name, "expected el-centro, kobe, morgan-hill or file");
}

GroundMotion parseRecordCsv(const std::string& text, const std::string& key, const std::string& value) {
    GroundMotion g;
    size_t lineNo = 0;
    for (const std::string& raw : split(text, '\n')) {
        ++lineNo;
        const std::string line = trim(raw);
        if (line.empty() || line[0] == '#') continue;
        const std::vector<std::string> f = split(line, ',');
        const std::string where = "line " + std::to_string(lineNo) + ": ";
        if (f.size() != 2) throw ConfigError(key, value, where + "expected two columns t, a_g");
        const auto t = readReal(trim(f[0])), a = readReal(trim(f[1]));
        if (!t || !a) {
            if (g.t.empty() && lineNo == 1) continue;  // a header line
            throw ConfigError(key, value, where + "expected two finite numbers t [s], a_g [m/s^2]");
        }
        if (!g.t.empty() && !(*t > g.t.back()))
            throw ConfigError(key, value, where + "t must increase strictly");
        g.t.push_back(*t);
        g.a.push_back(*a);
    }
    if (g.t.size() < 2) throw ConfigError(key, value, "a record needs at least two samples");
    return g;
}

const ParamList<SeismicParams>& SeismicParams::params() {
    using S = SeismicParams;
    std::vector<std::string> records = benchmarkRecordNames();
    records.push_back("file");
    static const auto list =
        ParamList<S>()
            .choice("seismic.record", &S::record, records,
                    "the ground motion (the benchmark's records, docs/MODEL.md section 18), or file: "
                    "seismic.file")
            .declare(
                ParamSpec::text("seismic.file", "", "-",
                                "seismic.record = file: a CSV of t [s], a_g [m/s^2], linearly interpolated"))
            .real("seismic.intensity", &S::intensity, "-",
                  "scale of the record's acceleration (the benchmark's runs: 0.4)", ParamCheck::Positive)
            .choice(
                "seismic.partition", &S::partition, {"1", "2", "3", "4", "file"},
                "the benchmark's partitioning case of the frame (floor masses 1000, 1100, 1300, 1000 kg), "
                "or file: seismic.frame_file")
            .declare(ParamSpec::text(
                "seismic.frame_file", "", "-",
                "seismic.partition = file: a JSON frame {\"M\", \"K\", \"C\"} [kg, N/m, N s/m]"))
            .choice("seismic.actuator", &S::actuator, {"plant", "ideal"},
                    "plant: the configured actuator, specimen, controller and engine in the sampled loop; "
                    "ideal: the specimen follows the target exactly")
            .choice("seismic.force", &S::force, {"load-cell", "difference"},
                    "the force the substructure sees: load-cell, the loop's force reading (the rod's "
                    "force, its noise sensors.force_rms); difference, k_e x + c_e Dx + m_e D(Dx) of the "
                    "measured displacement, D the difference over a sample (the benchmark's Simulink "
                    "Derivative blocks; needs sensors.noise = off)")
            .choice("seismic.integration", &S::integration, {"exact", "rk4"},
                    "the frames' steps: exact, with a_g and the force held over the sample; rk4, one "
                    "classical RK4 step per sample with a_g at its stages' instants and the force held "
                    "(the benchmark's Simulink ode4)")
            .real("seismic.converter_step", &S::converterStep, "m",
                  "the A/D and D/A quantizer's step around the controller (the benchmark's 18 bits: 2^-18; "
                  "0: off)",
                  ParamCheck::NonNegative)
            .real("seismic.converter_limit", &S::converterLimit, "m",
                  "the A/D and D/A saturation around the controller (the benchmark's 3.8; 0: none)",
                  ParamCheck::NonNegative);
    return list;
}

std::vector<ParamSpec> seismicParameterSpecs() { return SeismicParams::params().specs(); }

SeismicParams SeismicParams::fromConfig(const Config& cfg) {
    SeismicParams s = params().read(cfg);
    s.file = cfg.getString("seismic.file");
    s.frameFile = cfg.getString("seismic.frame_file");
    if (s.record == "file" && s.file.empty())
        throw ConfigError("seismic.file", "", "seismic.record = file needs the record's file");
    if (s.record != "file" && !s.file.empty())
        throw ConfigError("seismic.file", s.file,
                          "only seismic.record = file reads it (seismic.record is " + s.record + ")");
    if (s.partition == "file" && s.frameFile.empty())
        throw ConfigError("seismic.frame_file", "", "seismic.partition = file needs the frame's file");
    if (s.partition != "file" && !s.frameFile.empty())
        throw ConfigError(
            "seismic.frame_file", s.frameFile,
            "only seismic.partition = file reads it (seismic.partition is " + s.partition + ")");
    return s;
}

GroundMotion SeismicParams::groundMotion() const {
    const GroundMotion g = record == "file"
                               ? parseRecordCsv(readFile(file, "seismic.file"), "seismic.file", file)
                               : benchmarkRecord(record);
    return g.scaled(intensity);
}

FramePartition SeismicParams::frame() const {
    const FrameMatrices f = partition == "file" ? parseFrameJson(readFile(frameFile, "seismic.frame_file"),
                                                                 "seismic.frame_file", frameFile)
                                                : benchmarkFrame(std::stoi(partition));
    return partitionFrame(f, physical);
}

}  // namespace vrths
