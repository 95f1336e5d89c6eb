#include "Figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace vrths {

namespace {

std::vector<double> scaled(std::vector<double> v, double factor) {
    for (double& x : v) x *= factor;
    return v;
}

Curve curve(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
            LineStyle style = LineStyle::Solid, double width = 1.4) {
    Curve c;
    c.label = std::move(label);
    c.x = std::move(x);
    c.y = std::move(y);
    c.color = color;
    c.style = style;
    c.width = width;
    return c;
}

/// A copy of a whose x range is [x0, x1] (the data outside are clipped by range).
Axes zoomed(Axes a, double x0, double x1, const std::string& title) {
    a.xMin = x0;
    a.xMax = x1;
    a.title = title;
    return a;
}

/// The other run's column at the instants t (linear interpolation).
std::vector<double> resampled(const RunRecording& run, const std::string& column,
                              const std::vector<double>& t) {
    const int c = run.series().column(column);
    if (c < 0) throw std::runtime_error(run.directory() + ": no column " + column);
    std::vector<double> v;
    v.reserve(t.size());
    for (double ti : t) v.push_back(run.valueAt(c, ti));
    return v;
}

std::string runLabel(const RunRecording& run, int index) {
    return run.controller().empty() ? "run " + std::to_string(index + 1) : run.controller();
}

/// The magnitude [dB] and unwrapped phase [deg] of r inside the axes' x range, one curve each.
void addBodeCurves(Axes& mag, Axes& phase, const FrequencyResponse& r, const std::string& label, Rgb color,
                   LineStyle style, double width) {
    std::vector<double> f, db;
    std::vector<std::complex<double>> h;
    for (size_t k = 0; k < r.frequencyHz.size(); ++k) {
        if (r.frequencyHz[k] < mag.xMin || r.frequencyHz[k] > mag.xMax) continue;
        f.push_back(r.frequencyHz[k]);
        h.push_back(r.value[k]);
        db.push_back(20 * std::log10(std::max(std::abs(r.value[k]), 1e-12)));
    }
    mag.curves.push_back(curve(label, f, db, color, style, width));
    phase.curves.push_back(curve(label, f, unwrappedPhaseDeg(h), color, style, width));
}

/// The two axes of a Bode plot over [fMin, fMax] (magnitude with the legend, then phase).
std::pair<Axes, Axes> bodeAxes(const std::string& title, double fMin, double fMax) {
    Axes mag, phase;
    mag.title = title;
    mag.xLabel = phase.xLabel = "frequency f [Hz]";
    mag.yLabel = "magnitude [dB]";
    phase.title = "phase";
    phase.yLabel = "phase [deg]";
    mag.logX = phase.logX = true;
    mag.xMin = phase.xMin = fMin;
    mag.xMax = phase.xMax = fMax;
    phase.legend = LegendPlace::None;
    return {mag, phase};
}

double samplePeriod(const RunRecording& run) {
    const auto& s = run.series();
    if (s.rows() < 2) throw std::runtime_error("run has fewer than two samples");
    return (run.endTime() - run.startTime()) / double(s.rows() - 1);
}

Figure chirpFigure(const std::vector<RunRecording>& runs, double zoomSeconds, bool error) {
    if (runs.empty()) throw std::invalid_argument("chirp figure: no runs");
    Axes full;
    full.xLabel = "time t [s]";
    if (error) {
        full.title = "Tracking error of the shaking table, 0.1-5 Hz chirp";
        full.yLabel = "x#dtable#u - x#dref#u [mm]";
    } else {
        full.title = "Fig. 6: tracking displacement of the shaking table, 0.1-5 Hz chirp";
        full.yLabel = "displacement [mm]";
        const RunRecording& r0 = runs.front();
        full.curves.push_back(curve("reference x#dref#u", r0.column("t"), scaled(r0.column("x_ref"), 1e3),
                                    seriesColor("reference"), LineStyle::Dashed, 1.6));
    }
    double tEnd = 0;
    for (size_t i = 0; i < runs.size(); ++i) {
        const RunRecording& r = runs[i];
        std::vector<double> y = r.column("x_table");
        if (error) {
            const auto ref = r.column("x_ref");
            for (size_t k = 0; k < y.size(); ++k) y[k] -= ref[k];
        }
        full.curves.push_back(
            curve(runLabel(r, int(i)), r.column("t"), scaled(y, 1e3), seriesColor(r.controller(), int(i))));
        tEnd = std::max(tEnd, r.endTime());
    }
    Figure f;
    f.axes.push_back(full);
    char title[96];
    std::snprintf(title, sizeof title, "zoom on the last %g s", zoomSeconds);
    f.axes.push_back(zoomed(full, std::max(0.0, tEnd - zoomSeconds), tEnd, title));
    f.axes.back().legend = LegendPlace::None;
    stackAxes(f);
    return f;
}

}  // namespace

Figure chirpTrackingFigure(const std::vector<RunRecording>& runs, double zoomSeconds) {
    return chirpFigure(runs, zoomSeconds, false);
}

Figure chirpErrorFigure(const std::vector<RunRecording>& runs, double zoomSeconds) {
    return chirpFigure(runs, zoomSeconds, true);
}

Figure wheelsetFigure(const RunRecording& standard, const std::vector<RunRecording>& runs) {
    Axes full;
    full.title = "Fig. 7: response displacement of the wheel set in RTHS";
    full.xLabel = "time t [s]";
    full.yLabel = "x#dtable#u [mm]";
    const auto ts = standard.column("t");
    const auto xs = standard.column("x_table");
    full.curves.push_back(
        curve("standard model", ts, scaled(xs, 1e3), seriesColor("standard"), LineStyle::Dashed, 1.8));
    for (size_t i = 0; i < runs.size(); ++i)
        full.curves.push_back(curve(runLabel(runs[i], int(i)), runs[i].column("t"),
                                    scaled(runs[i].column("x_table"), 1e3),
                                    seriesColor(runs[i].controller(), int(i))));
    // Zoom on the standard model's largest |x| (0.3 s either side).
    size_t peak = 0;
    for (size_t k = 0; k < xs.size(); ++k)
        if (std::abs(xs[k]) > std::abs(xs[peak])) peak = k;
    const double tp = ts.empty() ? 0.0 : ts[peak];
    Figure f;
    f.axes.push_back(full);
    f.axes.push_back(zoomed(full, std::max(ts.empty() ? 0.0 : ts.front(), tp - 0.3), tp + 0.3,
                            "zoom on the largest peak of the standard model"));
    f.axes.back().legend = LegendPlace::None;
    stackAxes(f);
    return f;
}

Figure wheelsetErrorFigure(const RunRecording& standard, const std::vector<RunRecording>& runs) {
    Axes a;
    a.title = "Wheel-set displacement error against the standard model";
    a.xLabel = "time t [s]";
    a.yLabel = "x#dtable#u - x#dtable,standard#u [mm]";
    for (size_t i = 0; i < runs.size(); ++i) {
        const auto t = runs[i].column("t");
        auto e = runs[i].column("x_table");
        const auto s = resampled(standard, "x_table", t);
        for (size_t k = 0; k < e.size(); ++k) e[k] -= s[k];
        a.curves.push_back(
            curve(runLabel(runs[i], int(i)), t, scaled(e, 1e3), seriesColor(runs[i].controller(), int(i))));
    }
    Figure f;
    f.axes.push_back(a);
    stackAxes(f);
    return f;
}

FrequencyResponse tableTransferEstimate(const RunRecording& run, const WelchOptions& options) {
    return estimateTransferH1(run.column("x_ref"), run.column("x_table"), samplePeriod(run), options);
}

Figure bodeFigure(const std::vector<RunRecording>& runs, const Eigen::MatrixXd& A, const Eigen::VectorXd& B,
                  const Eigen::RowVectorXd& C, const BodeOptions& o) {
    auto [mag, phase] =
        bodeAxes("Table transfer function x#dtable#u/x#dref#u: H1 estimate and Eq. 5 model", o.fMin, o.fMax);
    const FrequencyResponse model = stateSpaceFrequencyResponse(A, B, C, logFrequencies(o.fMin, o.fMax, 300));
    addBodeCurves(mag, phase, model, o.modelLabel, seriesColor("reference"), LineStyle::Dashed, 1.8);
    for (size_t i = 0; i < runs.size(); ++i)
        addBodeCurves(mag, phase, tableTransferEstimate(runs[i], o.welch), runLabel(runs[i], int(i)),
                      seriesColor(runs[i].controller(), int(i)), LineStyle::Solid, 1.6);
    Figure f;
    f.axes = {mag, phase};
    stackAxes(f);
    return f;
}

Figure tuneConvergenceFigure(const std::vector<double>& objective, const std::string& objectiveLabel,
                             const std::string& who) {
    Axes a;
    a.title = "tuning of " + who + ": " + objectiveLabel + " per evaluation";
    a.xLabel = "evaluation";
    a.yLabel = objectiveLabel;
    std::vector<double> n, v, bestN, best;
    double b = INFINITY, first = NAN, top = 0;
    for (size_t i = 0; i < objective.size(); ++i) {
        if (!std::isfinite(objective[i])) continue;
        if (!std::isfinite(first)) first = objective[i];
        n.push_back(double(i));
        v.push_back(objective[i]);
        top = std::max(top, objective[i]);
        b = std::min(b, objective[i]);
        bestN.push_back(double(i));
        best.push_back(b);
    }
    a.curves.push_back(curve("each evaluation", n, v, seriesColor("none"), LineStyle::Solid, 0.6));
    a.curves.push_back(curve("best so far", bestN, best, seriesColor(who), LineStyle::Solid, 2.0));
    a.xMin = 0;
    a.xMax = double(std::max<size_t>(objective.size(), 2) - 1);
    if (std::isfinite(first) && top > 3 * first) {
        a.yMin = 0;
        a.yMax = 3 * first;
    }
    a.legend = LegendPlace::TopRight;
    Figure f;
    f.axes.push_back(a);
    stackAxes(f);
    return f;
}

Figure trackPsdFigure(const std::string& title, const std::vector<double>& omega,
                      const std::vector<double>& psd, const std::vector<double>& spectrumOmega,
                      const std::vector<double>& spectrum) {
    Axes a;
    a.title = title;
    a.xLabel = "spatial angular frequency #gW [rad/m]";
    a.yLabel = "log#d10#u PSD [m#u2#d/(rad/m)]";
    a.logX = true;
    a.legend = LegendPlace::BottomLeft;
    const auto log10Of = [](const std::vector<double>& x, const std::vector<double>& y,
                            std::vector<double>& xo, std::vector<double>& yo) {
        for (size_t i = 0; i < x.size() && i < y.size(); ++i)
            if (x[i] > 0 && y[i] > 0) {
                xo.push_back(x[i]);
                yo.push_back(std::log10(y[i]));
            }
    };
    std::vector<double> x, y;
    log10Of(omega, psd, x, y);
    a.curves.push_back(curve("sample: Welch estimate", x, y, seriesColor("drc"), LineStyle::Solid, 1.4));
    if (!spectrum.empty()) {
        std::vector<double> xs, ys;
        log10Of(spectrumOmega, spectrum, xs, ys);
        a.curves.push_back(
            curve("spectrum S(#gW)", xs, ys, seriesColor("reference"), LineStyle::Dashed, 1.8));
    }
    Figure f;
    f.axes = {a};
    stackAxes(f);
    return f;
}

namespace {

/// "1-4", "1,3", "1-2,4": table numbers (0-based in, 1-based out), runs of consecutive ones joined.
std::string tableList(const std::vector<int>& tables) {
    std::string text;
    for (size_t i = 0; i < tables.size();) {
        size_t k = i;
        while (k + 1 < tables.size() && tables[k + 1] == tables[k] + 1) ++k;
        text += (text.empty() ? "" : ",") + std::to_string(tables[i] + 1);
        if (k > i) text += (k == i + 1 ? "," : "-") + std::to_string(tables[k] + 1);
        i = k + 1;
    }
    return text;
}

}  // namespace

Figure runTimeSeriesFigure(const RunRecording& run) {
    const auto t = run.column("t");
    const std::string who = run.command() + " " + run.controller();
    // Numbered tables (the car's x_table_1 .. x_table_N): one curve per
    // table, its number in the legend; the references that are equal drawn
    // once, named by every table whose reference they are.
    const bool numbered = run.numberedTables();
    const int T = std::max(1, run.tables());
    std::vector<std::string> tables;
    for (int j = 0; j < T; ++j) tables.push_back(numbered ? "_" + std::to_string(j + 1) : "");
    const auto label = [&](const char* symbol, const std::string& which) {
        return std::string(symbol) + (which.empty() ? "" : "," + which) + "#u";
    };
    const auto number = [&](size_t j) { return numbered ? std::to_string(j + 1) : std::string(); };
    const auto tableColor = [&](size_t j, const char* single) {
        return numbered ? seriesColor("", int(j)) : seriesColor(single);
    };
    std::vector<Axes> axes;
    Axes a;
    a.title = who + ": platen displacement" + (numbered ? " of each table" : "");
    a.xLabel = "time t [s]";
    a.yLabel = "displacement [mm]";
    std::vector<std::vector<int>> sameReference;  // tables grouped by equal x_ref_j
    std::vector<std::vector<double>> references;
    for (int j = 0; j < T; ++j) {
        const auto ref = run.column("x_ref" + tables[size_t(j)]);
        const auto same = std::find(references.begin(), references.end(), ref);
        if (same != references.end()) {
            sameReference[size_t(same - references.begin())].push_back(j);
            continue;
        }
        references.push_back(ref);
        sameReference.push_back({j});
    }
    for (size_t g = 0; g < references.size(); ++g) {
        const size_t j = size_t(sameReference[g][0]);
        a.curves.push_back(
            curve(label("x#dref", numbered ? tableList(sameReference[g]) : ""), t, scaled(references[g], 1e3),
                  j == 0 ? seriesColor("reference") : tableColor(j, "reference"), LineStyle::Dashed, 1.4));
    }
    for (size_t j = 0; j < tables.size(); ++j)
        a.curves.push_back(curve(label("x#dtable", number(j)), t,
                                 scaled(run.column("x_table" + tables[j]), 1e3), tableColor(j, "drc")));
    axes.push_back(a);
    if (!run.column("u_cmd" + tables[0]).empty()) {
        Axes u;
        u.title = "command into the table's proportional loop";
        u.xLabel = "time t [s]";
        u.yLabel = "u#dcmd#u [mm]";
        for (size_t j = 0; j < tables.size(); ++j)
            u.curves.push_back(curve(label("u#dcmd", number(j)), t,
                                     scaled(run.column("u_cmd" + tables[j]), 1e3), tableColor(j, "outer")));
        axes.push_back(u);
    }
    if (!run.column("p_load" + tables[0]).empty()) {
        double peak = 0;
        for (const auto& j : tables)
            for (double v : run.column("p_load" + j)) peak = std::max(peak, std::abs(v));
        const bool kPa = peak < 1e5;  // small pressures (vbi) read better in kPa
        Axes p;
        p.title = "load pressure";
        p.xLabel = "time t [s]";
        p.yLabel = kPa ? "p#dL#u [kPa]" : "p#dL#u [MPa]";
        for (size_t j = 0; j < tables.size(); ++j)
            p.curves.push_back(curve(label("p#dL", number(j)), t,
                                     scaled(run.column("p_load" + tables[j]), kPa ? 1e-3 : 1e-6),
                                     tableColor(j, "dob")));
        axes.push_back(p);
    }
    if (run.hasBridge()) {
        Axes m;
        m.title = "midspan deflections (downward positive)";
        m.xLabel = "time t [s]";
        m.yLabel = "deflection [mm]";
        for (int k = 1;; ++k) {
            const auto v = run.column("midspan_" + std::to_string(k));
            if (v.empty()) break;
            m.curves.push_back(curve("span " + std::to_string(k), t, scaled(v, 1e3), seriesColor("", k - 1)));
        }
        axes.push_back(m);
        if (!run.column("F_I").empty()) {
            Axes fi;
            fi.title = "wheel-rail force on the bridge";
            fi.xLabel = "time t [s]";
            fi.yLabel = "F#dI#u [kN]";
            fi.curves.push_back(curve("F#dI#u", t, scaled(run.column("F_I"), 1e-3), seriesColor("none")));
            axes.push_back(fi);
        } else if (!run.column("F_I_1").empty()) {  // the car: each axle's
            Axes fi;
            fi.title = "each axle's force on the bridge";
            fi.xLabel = "time t [s]";
            fi.yLabel = "F#dI#u [kN]";
            for (int i = 1; !run.column("F_I_" + std::to_string(i)).empty(); ++i)
                fi.curves.push_back(curve("F#dI," + std::to_string(i) + "#u", t,
                                          scaled(run.column("F_I_" + std::to_string(i)), 1e-3),
                                          seriesColor("", i - 1)));
            axes.push_back(fi);
        }
    }
    for (auto& ax : axes)
        if (ax.curves.size() == 1) ax.legend = LegendPlace::None;  // the y label names the one curve
    Figure f;
    f.axes = axes;
    f.height = 240 * int(axes.size());
    stackAxes(f);
    return f;
}

Figure identificationFigure(const IdentificationFigureData& d) {
    std::vector<Axes> axes;
    Axes x;
    x.title = "Identification: measured and identified displacement (the recorded command as input)";
    x.xLabel = "time t [s]";
    x.yLabel = "displacement [mm]";
    x.curves.push_back(
        curve("measured", d.t, scaled(d.measuredX, 1e3), seriesColor("reference"), LineStyle::Solid, 1.0));
    for (size_t i = 0; i < d.models.size(); ++i)
        x.curves.push_back(curve(d.models[i].label, d.t, scaled(d.models[i].x, 1e3),
                                 seriesColor("", int(i) + 1), LineStyle::Dashed, 1.4));
    axes.push_back(x);
    if (!d.measuredF.empty()) {
        Axes F;
        F.title = "actuator force A#dp#u p#dL#u";
        F.xLabel = "time t [s]";
        F.yLabel = "force [kN]";
        F.curves.push_back(curve("measured", d.t, scaled(d.measuredF, 1e-3), seriesColor("reference"),
                                 LineStyle::Solid, 1.0));
        for (size_t i = 0; i < d.models.size(); ++i)
            if (!d.models[i].F.empty())
                F.curves.push_back(curve(d.models[i].label, d.t, scaled(d.models[i].F, 1e-3),
                                         seriesColor("", int(i) + 1), LineStyle::Dashed, 1.4));
        axes.push_back(F);
    }
    auto [mag, phase] = bodeAxes(
        "x/u: H1 estimate of the record and the identified models (Eq. 13 linearized)", d.fMin, d.fMax);
    addBodeCurves(mag, phase, d.h1, "H1 estimate", seriesColor("reference"), LineStyle::Solid, 1.6);
    const std::vector<double> f = logFrequencies(d.fMin, d.fMax, 300);
    const Eigen::RowVectorXd C = Eigen::RowVector3d(1, 0, 0);
    for (size_t i = 0; i < d.models.size(); ++i)
        addBodeCurves(mag, phase, stateSpaceFrequencyResponse(d.models[i].A, d.models[i].B, C, f),
                      d.models[i].label, seriesColor("", int(i) + 1), LineStyle::Dashed, 1.6);
    axes.push_back(mag);
    axes.push_back(phase);
    Figure fig;
    fig.height = 300 * int(axes.size());
    fig.axes = axes;
    stackAxes(fig);
    return fig;
}

Figure durationHistogramFigure(const std::string& title, const std::vector<DurationBins>& series) {
    // Tenths of a decade from 0.1 us: bin i is [0.1 us 10^(i/10), 0.1 us 10^((i+1)/10)).
    static constexpr double kLowestUs = 0.1;
    static constexpr int kPerDecade = 10;
    const auto binOf = [](double us) {
        return std::max(0, int(std::floor(kPerDecade * std::log10(std::max(us, kLowestUs) / kLowestUs))));
    };
    const auto edge = [](int i) { return kLowestUs * std::pow(10.0, double(i) / kPerDecade); };
    Axes a;
    a.title = title;
    a.xLabel = "duration [us]";
    a.yLabel = "share of the samples [%]";
    a.logX = true;
    a.yMin = 0;
    int lo = 1 << 30, hi = 0;
    int index = 0;
    double top = 0;
    for (const DurationBins& d : series) {
        std::map<int, double> share;
        double total = 0;
        for (size_t i = 0; i < d.count.size(); ++i) total += double(d.count[i]);
        for (size_t i = 0; i < d.count.size(); ++i) {
            // The bin's geometric centre decides (the source's bins are ~1 % wide).
            const double us = 1e6 * (d.lower[i] > 0 ? std::sqrt(d.lower[i] * d.upper[i]) : d.upper[i] / 2);
            share[binOf(us)] += 100.0 * double(d.count[i]) / std::max(total, 1.0);
        }
        if (share.empty()) continue;
        std::vector<double> x, y;
        const int first = share.begin()->first, last = share.rbegin()->first;
        lo = std::min(lo, first);
        hi = std::max(hi, last + 1);
        x.push_back(edge(first));
        y.push_back(0);
        for (int i = first; i <= last; ++i) {
            const double v = share.count(i) ? share[i] : 0.0;
            x.insert(x.end(), {edge(i), edge(i + 1)});
            y.insert(y.end(), {v, v});
        }
        x.push_back(edge(last + 1));
        y.push_back(0);
        top = std::max(top, *std::max_element(y.begin(), y.end()));
        a.curves.push_back(curve(d.label, x, y, seriesColor(d.label, index++), LineStyle::Solid, 1.6));
    }
    if (hi > lo) {
        a.xMin = edge(lo);
        a.xMax = edge(hi);
        a.yMax = 1.15 * top;  // room for the legend above the tallest bin
    }
    a.legend = LegendPlace::TopRight;
    Figure f;
    f.axes.push_back(a);
    stackAxes(f);
    return f;
}

}  // namespace vrths
