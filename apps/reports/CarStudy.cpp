#include "CarStudy.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "apps/runs/Sweep.h"
#include "models/Config.h"
#include "models/Files.h"
#include "models/Numbers.h"

namespace fs = std::filesystem;

namespace vrths {

std::vector<CarStudyCase> carStudyCases(const Study& study,
                                        const std::vector<std::map<std::string, double>>& metrics,
                                        const std::string& source) {
    Sweep sweep(study, Config(), SweepOutput{});  // each case's parameters, composed as the sweep did
    std::vector<CarStudyCase> cases;
    for (size_t c = 0; c < sweep.numCases(); ++c) {
        const Config cfg = sweep.caseConfig(c);
        if (cfg.getString("specimen") != "car")
            throw ConfigError("run", source,
                              "case " + sweep.caseId(c) + " is not of the car (specimen = car)");
        CarStudyCase k;
        k.irregularity = cfg.getString("irregularity");
        k.speedKmh = cfg.getReal("run.speed_kmh");
        k.tables = int(cfg.getInt("tables"));
        k.controller = cfg.getString("controller");
        if (c < metrics.size())
            for (int j = 1; j <= k.tables; ++j) {
                const auto it =
                    metrics[c].find("standard.tables_" + std::to_string(j) + ".wheelset_nrms_error_percent");
                if (it == metrics[c].end()) {
                    k.tableNrms.clear();
                    break;
                }
                k.tableNrms.push_back(it->second);
            }
        cases.push_back(k);
    }
    return cases;
}

double carTablePlace(const std::vector<int>& counts, int tables, int j) {
    double x = 1;
    for (int n : counts) {
        if (n == tables) return x + j;
        x += n + 1;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

Figure carTablesFigure(const std::vector<CarStudyCase>& cases) {
    std::vector<std::pair<std::string, double>> panels;  // (track, speed) in the cases' order
    std::vector<std::string> controllers;
    std::set<int> countSet;
    for (const auto& k : cases) {
        if (k.tableNrms.empty()) continue;
        const std::pair<std::string, double> p{k.irregularity, k.speedKmh};
        if (std::find(panels.begin(), panels.end(), p) == panels.end()) panels.push_back(p);
        if (std::find(controllers.begin(), controllers.end(), k.controller) == controllers.end())
            controllers.push_back(k.controller);
        countSet.insert(k.tables);
    }
    const std::vector<int> counts(countSet.begin(), countSet.end());
    // The x axis in words: each table's number under its place, the count
    // of tables under the car centred under its places.
    std::vector<Axes::XTick> ticks;
    for (int n : counts) {
        for (int j = 0; j < n; ++j)
            ticks.push_back({carTablePlace(counts, n, j), "table " + std::to_string(j + 1), 0});
        const double x0 = carTablePlace(counts, n, 0), x1 = carTablePlace(counts, n, n - 1);
        ticks.push_back(
            {0.5 * (x0 + x1), n == 1 ? "1 table under the car" : std::to_string(n) + " tables", 1});
    }
    // Whole decades, so that the logarithmic axes are labelled.
    double lo = 1e300, hi = 0;
    for (const auto& k : cases)
        for (double v : k.tableNrms)
            if (v > 0 && std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Figure f;
    f.width = 1000;
    f.height = std::max(300, 250 * int(panels.size()));
    for (const auto& p : panels) {
        Axes a;
        a.title = "The car on its tables: " + std::string(p.first == "none" ? "smooth track" : p.first) +
                  ", " + formatExact(p.second) + " km/h";
        a.xLabel = "";
        a.xTicks = ticks;
        // One legend, on the top axes (the others keep its room, stackAxes).
        if (!f.axes.empty()) a.legend = LegendPlace::None;
        a.yLabel = "wheel-set NRMS error [%]";
        a.logY = true;
        if (hi > 0) {
            a.yMin = std::pow(10.0, std::floor(std::log10(lo)));
            a.yMax = std::pow(10.0, std::ceil(std::log10(hi)));
        }
        a.xMin = 0.3;
        a.xMax = carTablePlace(counts, counts.back(), counts.back() - 1) + 0.7;
        for (size_t i = 0; i < controllers.size(); ++i) {
            Curve c;
            c.label = controllers[i];
            c.color = seriesColor(controllers[i]);  // the others' palette from its first colour
            // Where two controllers' errors agree (drc and drc-preview on
            // smooth track) the later one's thinner dashed line lies on the
            // earlier one's wider line, so both show.
            c.width = 1.6 + 0.7 * double(controllers.size() - 1 - i);
            if (i >= 3) c.style = LineStyle::Dashed;
            for (const auto& k : cases) {
                if (k.tableNrms.empty() || k.controller != controllers[i] || k.irregularity != p.first ||
                    k.speedKmh != p.second)
                    continue;
                for (size_t j = 0; j < k.tableNrms.size(); ++j) {
                    const double x = carTablePlace(counts, k.tables, int(j));
                    c.x.insert(c.x.end(), {x - 0.4, x + 0.4});
                    c.y.insert(c.y.end(), {k.tableNrms[j], k.tableNrms[j]});
                }
                c.x.push_back(nan);  // each count its own line
                c.y.push_back(nan);
            }
            a.curves.push_back(c);
        }
        f.axes.push_back(a);
    }
    stackAxes(f);
    return f;
}

std::vector<std::string> writeCarStudyFigure(const std::string& dir, const std::string& outDir, int width,
                                             int height) {
    const std::string studyFile = dir + "/study.ini";
    if (!fs::is_regular_file(studyFile))
        throw ConfigError("run", dir, "no study.ini: not a sweep's directory");
    const Study study = readStudy(studyFile);
    SweepOutput where;
    where.dir = dir;
    Sweep sweep(study, Config(), where);
    std::vector<std::map<std::string, double>> metrics(sweep.numCases());
    bool any = false;
    for (size_t c = 0; c < sweep.numCases(); ++c) {
        const std::string m = sweep.caseDir(c) + "/metrics.json";
        if (!fs::is_regular_file(m)) continue;
        try {
            metrics[c] = flattenMetrics(readFile(m, "run"));
            any = true;
        } catch (const std::exception&) {
            // an unfinished case's record: left out of the figure as a case without a comparison
        }
    }
    if (!any) throw ConfigError("run", dir, "no case of the sweep has metrics.json (sweep.save = summary?)");
    Figure f = carTablesFigure(carStudyCases(study, metrics, dir));
    if (f.axes.empty())
        throw ConfigError("run", dir, "no case of the car study was compared with the standard model");
    resizeFigure(f, width, height);
    prepareOutputDir(outDir);
    return writeFigureFiles(f, outDir + "/car_tables");
}

}  // namespace vrths
