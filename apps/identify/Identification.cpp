#include "Identification.h"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "LeastSquares.h"
#include "models/Metrics.h"
#include "models/ReferenceModel.h"
#include "models/Text.h"
#include "models/TimeSeries.h"
#include "render/Figures.h"

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// An H1 bin counts (figure, comparison) with at least this coherence and
/// this fraction of the largest bin's input power (-30 dB).
constexpr double kMinCoherence = 0.95;
constexpr double kMinInputPower = 1e-3;

double fitPercent(const std::vector<double>& measured, const std::vector<double>& model) {
    double m = 0;
    for (double x : measured) m += x;
    m /= double(measured.size());
    double se = 0, sv = 0;
    for (size_t k = 0; k < measured.size(); ++k) {
        se += (measured[k] - model[k]) * (measured[k] - model[k]);
        sv += (measured[k] - m) * (measured[k] - m);
    }
    return sv > 0 ? 100.0 * (1.0 - se / sv) : std::nan("");
}

/// The weighted output errors of one channel appended at r[offset..).
void putResiduals(const std::vector<double>& measured, const std::vector<double>& model, double scale,
                  Eigen::VectorXd& r, Eigen::Index offset) {
    for (size_t k = 0; k < measured.size(); ++k)
        r[offset + Eigen::Index(k)] = (model[k] - measured[k]) / scale;
}

bool allFinite(const std::vector<double>& v) {
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

/// p = start * exp(theta) for each parameter.
std::vector<double> fromLog(const Eigen::VectorXd& theta, const std::vector<double>& start) {
    std::vector<double> p(start.size());
    for (size_t i = 0; i < start.size(); ++i) p[i] = start[i] * std::exp(theta[Eigen::Index(i)]);
    return p;
}

std::vector<IdentifiedValue> valuesOf(const LeastSquaresResult& r, const std::vector<double>& start,
                                      const std::vector<std::pair<const char*, const char*>>& names) {
    const std::vector<double> p = fromLog(r.theta, start);
    std::vector<IdentifiedValue> out;
    for (size_t i = 0; i < p.size(); ++i) {
        const double c = r.covariance(Eigen::Index(i), Eigen::Index(i));
        out.push_back({names[i].first, names[i].second, p[i], std::abs(p[i]) * std::sqrt(c), start[i]});
    }
    return out;
}

std::complex<double> eq5Response(const LinearModelParams& m, double omega) {
    const std::complex<double> s(0.0, omega);
    return m.b3 / (s * s * s - m.a33 * s * s - m.a32 * s - m.a31);
}

double bandwidthHz(const LinearModelParams& m) {
    const double dc = std::abs(eq5Response(m, 0.0));
    const double target = dc / std::sqrt(2.0);
    double lo = 1e-3;
    for (double f = 1e-3; f < 1e5; f *= 1.02) {
        if (std::abs(eq5Response(m, 2 * kPi * f)) <= target) {
            double a = lo, b = f;
            for (int i = 0; i < 60; ++i) {
                const double c = 0.5 * (a + b);
                (std::abs(eq5Response(m, 2 * kPi * c)) > target ? a : b) = c;
            }
            return 0.5 * (a + b);
        }
        lo = f;
    }
    return std::nan("");
}

LinearModelParams withCoefficients(LinearModelParams m, const std::vector<double>& p) {
    m.a31 = p[0];
    m.a32 = p[1];
    m.a33 = p[2];
    m.b3 = p[3];
    return m;
}

PlantParams bareTable(const PlantParams& start, const std::vector<double>& p) {
    PlantParams plant = start;
    plant.specimen = SpecimenKind::Off;
    plant.table.valveGain = p[0] / start.table.kp;
    plant.table.leakage = p[1];
    plant.table.bulkModulus = p[2];
    plant.table.platenMass = p[3];
    return plant;
}

/// The bare table's response to u from rest at x0: x, F = A_p p_L, a.
bool simulateEq13(const PlantParams& plant, const std::vector<double>& u, double Ts, double x0, long substeps,
                  std::vector<double>& x, std::vector<double>& F, std::vector<double>& a) {
    ReferenceModel model(plant);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(model.size());
    s[0] = x0;
    const double area = plant.table.pistonArea, mass = plant.movingMass();
    x.resize(u.size());
    F.resize(u.size());
    a.resize(u.size());
    for (size_t k = 0; k < u.size(); ++k) {
        x[k] = s[0];
        F[k] = area * s[2];
        a[k] = F[k] / mass;
        if (!std::isfinite(s[0]) || !std::isfinite(s[2])) return false;
        if (k + 1 < u.size()) model.advance(s, &u[k], Ts, substeps);
    }
    return true;
}

}  // namespace

std::vector<double> simulateEq5(const LinearModelParams& m, const std::vector<double>& u, double Ts,
                                double x0, std::vector<double>* a) {
    const DiscreteModel d = LinearTableModel(m).discretizeZoh(Ts);
    Eigen::Vector3d s(x0, 0, 0);
    std::vector<double> x(u.size());
    if (a) a->resize(u.size());
    for (size_t k = 0; k < u.size(); ++k) {
        x[k] = s[0];
        if (a) (*a)[k] = s[2];
        s = d.Phi * s + d.Gamma * u[k];
    }
    return x;
}

LinearModelParams linearizedEq13(const TableParams& t, double movingMass) {
    // docs/MODEL.md section 10a: K_q = C_d w k_sv k_p sqrt(p_s / rho).
    const double kq = t.valveGain * t.kp * std::sqrt(t.supplyPressure / t.oilDensity);
    const double c = 4 * t.bulkModulus / t.volume;
    LinearModelParams m;
    m.a31 = -c * t.pistonArea * kq / movingMass;
    m.a32 = -c * t.pistonArea * t.pistonArea / movingMass;
    m.a33 = -c * t.leakage;
    m.b3 = -m.a31;
    m.platenMass = movingMass;
    return m;
}

Eq5Identification identifyEq5(const Recording& rec, const LinearModelParams& start) {
    const std::vector<double> p0{start.a31, start.a32, start.a33, start.b3};
    const bool useA = rec.hasAcceleration();
    const double sx = std::max(standardDeviation(rec.x), 1e-300),
                 sa = useA ? std::max(standardDeviation(rec.a), 1e-300) : 1.0;
    const Eigen::Index n = Eigen::Index(rec.size());
    const auto residuals = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
        std::vector<double> a;
        const std::vector<double> x =
            simulateEq5(withCoefficients(start, fromLog(theta, p0)), rec.u, rec.Ts, rec.x.front(), &a);
        if (!allFinite(x) || !allFinite(a)) return false;
        r.resize(useA ? 2 * n : n);
        putResiduals(rec.x, x, sx, r, 0);
        if (useA) putResiduals(rec.a, a, sa, r, n);
        return true;
    };
    const LeastSquaresResult lm = levenbergMarquardt(residuals, Eigen::VectorXd::Zero(4));
    Eq5Identification id;
    id.parameters = valuesOf(lm, p0, {{"a31", "1/s^3"}, {"a32", "1/s^2"}, {"a33", "1/s"}, {"b3", "1/s^3"}});
    id.model = withCoefficients(start, fromLog(lm.theta, p0));
    id.x = simulateEq5(id.model, rec.u, rec.Ts, rec.x.front(), &id.a);
    id.fits.push_back({"x", fitPercent(rec.x, id.x)});
    if (useA) id.fits.push_back({"a", fitPercent(rec.a, id.a)});
    const Eigen::EigenSolver<Eigen::Matrix3d> eig(LinearTableModel(id.model).A());
    for (int i = 0; i < 3; ++i) id.poles.push_back(eig.eigenvalues()[i]);
    id.dcGain = -id.model.b3 / id.model.a31;
    id.bandwidthHz = bandwidthHz(id.model);
    id.iterations = lm.iterations;
    id.converged = lm.converged;
    return id;
}

void checkModelChoice(const Recording& rec, const std::string& model) {
    if (model != "eq5" && model != "eq13" && model != "both")
        throw ConfigError("model", model, "expected eq5, eq13 or both");
    if (model != "eq5" && !rec.hasForce() && !rec.hasPressure())
        throw ConfigError("data " + oneLine(rec.source, kQuoteChars) +
                          ": the Eq. 13 fit needs the actuator force (F) or the load pressure (p): name the "
                          "column with --columns F=NAME or p=NAME");
}

Eq13Identification identifyEq13(const Recording& rec, const PlantParams& start, long substeps) {
    checkModelChoice(rec, "eq13");
    const TableParams& t0 = start.table;
    std::vector<double> Fm = rec.F;
    if (!rec.hasForce())
        for (double p : rec.p) Fm.push_back(t0.pistonArea * p);
    const std::vector<double> p0{t0.valveGain * t0.kp, t0.leakage, t0.bulkModulus, t0.platenMass};
    const bool useA = rec.hasAcceleration();
    const double sx = std::max(standardDeviation(rec.x), 1e-300),
                 sF = std::max(standardDeviation(Fm), 1e-300);
    const double sa = useA ? std::max(standardDeviation(rec.a), 1e-300) : 1.0;
    const Eigen::Index n = Eigen::Index(rec.size());
    const auto residuals = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
        std::vector<double> x, F, a;
        if (!simulateEq13(bareTable(start, fromLog(theta, p0)), rec.u, rec.Ts, rec.x.front(), substeps, x, F,
                          a))
            return false;
        r.resize((useA ? 3 : 2) * n);
        putResiduals(rec.x, x, sx, r, 0);
        putResiduals(Fm, F, sF, r, n);
        if (useA) putResiduals(rec.a, a, sa, r, 2 * n);
        return true;
    };
    const LeastSquaresResult lm = levenbergMarquardt(residuals, Eigen::VectorXd::Zero(4));
    Eq13Identification id;
    id.parameters = valuesOf(lm, p0,
                             {{"valve_gain_kp", "m^2/s/sqrt(Pa*m^3/kg)"},
                              {"leakage", "m^3/(s*Pa)"},
                              {"bulk_modulus", "Pa"},
                              {"moving_mass", "kg"}});
    const PlantParams plant = bareTable(start, fromLog(lm.theta, p0));
    id.table = plant.table;
    simulateEq13(plant, rec.u, rec.Ts, rec.x.front(), substeps, id.x, id.F, id.a);
    id.fits.push_back({"x", fitPercent(rec.x, id.x)});
    id.fits.push_back({"F", fitPercent(Fm, id.F)});
    if (useA) id.fits.push_back({"a", fitPercent(rec.a, id.a)});
    id.linearized = linearizedEq13(id.table, plant.movingMass());
    id.iterations = lm.iterations;
    id.converged = lm.converged;
    return id;
}

long commandPeriod(const std::vector<double>& u) {
    const size_t n = u.size();
    double energy = 0;
    for (double v : u) energy += v * v;
    for (size_t P = 64; P <= n / 2; ++P) {
        // Early exit: most lags fail within a few samples.
        const double limit = 1e-10 * energy;
        double d = 0;
        size_t k = 0;
        for (; k + P < n && d <= limit; ++k) d += (u[k + P] - u[k]) * (u[k + P] - u[k]);
        if (k + P >= n && d <= limit) return long(P);
    }
    return 0;
}

FrequencyResponse recordingH1(const Recording& rec) {
    WelchOptions w;
    const long P = commandPeriod(rec.u);
    if (P > 0) {
        // Whole periods per segment, no window, the first period (the
        // start-up transient) left out: every line falls on a bin, no leakage.
        const long periods = std::max(1L, std::min(4096L / P, long(rec.size()) / (4 * P)));
        w.segment = int(P * periods);
        w.overlap = 0;
        w.hann = false;
        const std::vector<double> u(rec.u.begin() + P, rec.u.end()), x(rec.x.begin() + P, rec.x.end());
        return estimateTransferH1(u, x, rec.Ts, w);
    }
    int L = 256;
    while (L < 4096 && size_t(2 * L) <= rec.size() / 4) L *= 2;
    w.segment = L;
    return estimateTransferH1(rec.u, rec.x, rec.Ts, w);
}

FrequencyResponse excitedBins(const FrequencyResponse& h1) {
    double peak = 0;
    for (double p : h1.inputPower) peak = std::max(peak, p);
    FrequencyResponse r;
    r.segments = h1.segments;
    for (size_t k = 0; k < h1.frequencyHz.size(); ++k)
        if (h1.coherence[k] >= kMinCoherence && h1.inputPower[k] >= kMinInputPower * peak) {
            r.frequencyHz.push_back(h1.frequencyHz[k]);
            r.value.push_back(h1.value[k]);
            r.coherence.push_back(h1.coherence[k]);
            r.inputPower.push_back(h1.inputPower[k]);
        }
    return r;
}

ResponseDeviation eq5Deviation(const LinearModelParams& m, const FrequencyResponse& h1, double fMaxHz) {
    ResponseDeviation d;
    d.fMaxHz = fMaxHz;
    const FrequencyResponse e = excitedBins(h1);
    for (size_t k = 0; k < e.frequencyHz.size(); ++k) {
        const double f = e.frequencyHz[k];
        if (!(f > 0 && f <= fMaxHz)) continue;
        const std::complex<double> ratio = eq5Response(m, 2 * kPi * f) / e.value[k];
        d.maxDb = std::max(d.maxDb, std::abs(20 * std::log10(std::abs(ratio))));
        d.maxDeg = std::max(d.maxDeg, std::abs(std::arg(ratio)) * 180 / kPi);
        ++d.bins;
    }
    return d;
}

Identification identify(const Recording& rec, const ColumnMap& columns, const std::string& model,
                        const Config& cfg) {
    checkModelChoice(rec, model);
    const PlantParams plant = PlantParams::fromConfig(cfg);
    const long substeps = EngineParams::fromConfig(cfg).substeps;
    const LinearModelParams start = LinearModelParams::fromConfig(cfg, plant.table);
    const auto t0 = std::chrono::steady_clock::now();
    Identification id;
    id.recording = rec;
    id.columns = columns;
    if (model != "eq13") id.eq5 = identifyEq5(rec, start);
    if (model != "eq5") id.eq13 = identifyEq13(rec, plant, substeps);
    id.h1 = recordingH1(rec);
    id.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return id;
}

namespace {

JsonObject parametersJson(const std::vector<IdentifiedValue>& values) {
    JsonObject o;
    for (const auto& v : values) {
        JsonObject p;
        p.set("value", v.value).set("std_error", v.stdError).set("start", v.start).set("unit", v.unit);
        o.set(v.name, p);
    }
    return o;
}

JsonObject fitsJson(const std::vector<ChannelFit>& fits) {
    JsonObject o;
    for (const auto& f : fits) o.set(f.channel, f.percent);
    return o;
}

JsonObject eq5Json(const LinearModelParams& m) {
    JsonObject o;
    o.set("a31", m.a31).set("a32", m.a32).set("a33", m.a33).set("b3", m.b3);
    return o;
}

JsonObject deviationJson(const ResponseDeviation& d) {
    JsonObject o;
    o.set("max_abs_db", d.maxDb)
        .set("max_abs_phase_deg", d.maxDeg)
        .set("up_to_hz", d.fMaxHz)
        .set("bins", d.bins);
    return o;
}

/// identified.ini's numbers: estimates, in the table format (10 digits).
std::string num(double v) { return formatTable(v); }

}  // namespace

std::vector<std::string> identificationProblems(const Identification& id) {
    std::vector<std::string> problems;
    const auto check = [&](const char* model, int iterations, bool converged,
                           const std::vector<IdentifiedValue>& values) {
        if (!converged)
            problems.push_back(std::string(model) + ": the fit did not converge (" +
                               std::to_string(iterations) + " iterations)");
        for (const auto& v : values) {
            const double ratio = v.value / v.start;
            if (!(ratio <= kPlausibleFactor && ratio >= 1.0 / kPlausibleFactor))
                problems.push_back(std::string(model) + ": " + v.name + " = " + num(v.value) + " " + v.unit +
                                   " is " + num(ratio) + " x its start " + num(v.start) +
                                   " (plausible: within a factor " + num(kPlausibleFactor) + ")");
        }
    };
    if (id.eq5) {
        const Eq5Identification& e = *id.eq5;
        check("Eq. 5", e.iterations, e.converged, e.parameters);
        for (const auto& p : e.poles)
            if (!(p.real() < 0)) {
                problems.push_back("Eq. 5: a pole at " + num(p.real()) + (p.imag() < 0 ? "" : "+") +
                                   num(p.imag()) + "j rad/s is not stable");
                break;
            }
    }
    if (id.eq13) check("Eq. 13", id.eq13->iterations, id.eq13->converged, id.eq13->parameters);
    return problems;
}

JsonObject identificationJson(const Identification& id) {
    JsonObject j;
    const std::vector<std::string> problems = identificationProblems(id);
    j.set("usable", problems.empty());
    j.set("problems", nlohmann::ordered_json(problems));
    j.set("data", id.recording.source);
    j.set("columns", id.columns.describe());
    j.set("samples", long(id.recording.size()));
    j.set("sample_period_s", id.recording.Ts);
    j.set("wall_time_s", id.wallSeconds);
    if (id.eq5) {
        const Eq5Identification& e = *id.eq5;
        JsonObject o;
        o.set("parameters", parametersJson(e.parameters));
        o.set("fit_percent", fitsJson(e.fits));
        nlohmann::ordered_json poles = nlohmann::ordered_json::array();
        for (const auto& p : e.poles) poles.push_back({p.real(), p.imag()});
        o.set("poles_rad_s", poles);
        o.set("dc_gain", e.dcGain);
        o.set("bandwidth_hz", e.bandwidthHz);
        o.set("h1_deviation", deviationJson(eq5Deviation(e.model, id.h1, 10.0)));
        o.set("iterations", long(e.iterations)).set("converged", e.converged);
        j.set("eq5", o);
    }
    if (id.eq13) {
        const Eq13Identification& e = *id.eq13;
        JsonObject o;
        o.set("parameters", parametersJson(e.parameters));
        JsonObject fixed;
        fixed.set("kp", e.table.kp)
            .set("volume", e.table.volume)
            .set("piston_area", e.table.pistonArea)
            .set("supply_pressure", e.table.supplyPressure)
            .set("oil_density", e.table.oilDensity);
        o.set("fixed", fixed);
        o.set("fit_percent", fitsJson(e.fits));
        o.set("linearized_eq5", eq5Json(e.linearized));
        o.set("h1_deviation_linearized", deviationJson(eq5Deviation(e.linearized, id.h1, 10.0)));
        o.set("iterations", long(e.iterations)).set("converged", e.converged);
        j.set("eq13", o);
    }
    JsonObject h;
    h.set("segments", long(id.h1.segments));
    h.set("resolution_hz", id.h1.frequencyHz.size() > 1 ? id.h1.frequencyHz[1] : 0.0);
    j.set("h1", h);
    return j;
}

std::string identifiedIni(const Identification& id) {
    std::string s = "# vrths identify --data " + oneLine(id.recording.source, kQuoteChars) + " (columns " +
                    id.columns.describe() + ")\n# read it with --config identified.ini\n";
    if (id.eq5) {
        const LinearModelParams& m = id.eq5->model;
        s += "\n# Eq. 5, the controllers' design model (output-error fit)\n[model]\n";
        s += "a31 = " + num(m.a31) + "\na32 = " + num(m.a32) + "\na33 = " + num(m.a33) +
             "\nb3 = " + num(m.b3) + "\n";
    }
    if (id.eq13) {
        const TableParams& t = id.eq13->table;
        s += "\n# Eq. 13, the plant (bare table; valve_gain = C_d*w*k_sv with table.kp = " + num(t.kp) +
             ", V_t fixed)\n[table]\n";
        s += "valve_gain = " + num(t.valveGain) + "\nleakage = " + num(t.leakage) +
             "\nbulk_modulus = " + num(t.bulkModulus) + "\nplaten_mass = " + num(t.platenMass) + "\n";
    }
    return s;
}

std::vector<std::string> writeIdentification(const Identification& id, const std::string& dir) {
    std::filesystem::create_directories(dir);
    const std::string json = dir + "/identified.json";
    const std::vector<std::string> problems = identificationProblems(id);
    // What an earlier identification left must not pass for this one's.
    for (const char* old : {"/identified.ini", "/identified.rejected.ini"}) std::remove((dir + old).c_str());
    identificationJson(id).write(json);
    std::string ini = dir + "/identified.ini";
    if (problems.empty()) {
        writeFileAtomically(ini, identifiedIni(id));
    } else {
        ini = dir + "/identified.rejected.ini";
        std::string text =
            "# NOT USABLE: this identification is no configuration of a table (vrths identify exited 3)\n";
        for (const auto& p : problems) text += "#   " + p + "\n";
        text += "# the values, commented out:\n";
        for (const std::string& line : split(identifiedIni(id), '\n'))
            if (!line.empty()) text += (line[0] == '#' ? "" : "# ") + line + "\n";
        writeFileAtomically(ini, text);
    }
    IdentificationFigureData fig;
    fig.t = id.recording.t;
    fig.measuredX = id.recording.x;
    fig.h1 = excitedBins(id.h1);
    if (id.eq5) {
        const LinearTableModel m(id.eq5->model);
        fig.models.push_back({"Eq. 5 identified", id.eq5->x, {}, m.A(), m.B()});
    }
    if (id.eq13) {
        fig.measuredF = id.recording.hasForce() ? id.recording.F : std::vector<double>{};
        if (fig.measuredF.empty())
            for (double p : id.recording.p) fig.measuredF.push_back(id.eq13->table.pistonArea * p);
        const LinearTableModel m(id.eq13->linearized);
        fig.models.push_back({"Eq. 13 identified", id.eq13->x, id.eq13->F, m.A(), m.B()});
    }
    std::vector<std::string> files{json, ini};
    for (const auto& f : writeFigureFiles(identificationFigure(fig), dir + "/identification"))
        files.push_back(f);
    return files;
}

}  // namespace vrths
