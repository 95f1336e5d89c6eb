#include "TuneFigure.h"

#include <algorithm>
#include <cmath>

#include "models/Json.h"
#include "render/Figures.h"
#include "render/Plot.h"

namespace vrths {

std::vector<std::string> writeTuneConvergence(const TuneResult& r, const std::string& dir) {
    std::vector<double> objective;
    for (const auto& e : r.evaluations) objective.push_back(e.objective);
    const std::string label = r.metric == r.objective ? r.objective : r.objective + " (" + r.metric + ")";
    return writeFigureFiles(tuneConvergenceFigure(objective, label, r.controller), dir + "/convergence");
}

std::vector<std::string> writeParetoFigure(const ParetoResult& r, const std::string& dir) {
    Axes top, bottom;
    const std::string what = std::string(commandName(r.runCase)) + " case, " + r.objective;
    top.title =
        "trade-off: " + what + " against the command's noise (each point a tuning under a noise bound)";
    top.yLabel = r.objective + " (nominal plant)";
    bottom.title = "the same settings on " + std::to_string(r.heldOut) + " held-out perturbed plants";
    bottom.yLabel = r.objective + " 95th percentile";
    bottom.xLabel = "command noise RMS [um]";
    top.logX = bottom.logX = true;
    int index = 0;
    for (const ParetoFront& f : r.fronts) {
        std::vector<const FrontPoint*> pts;
        for (const FrontPoint& p : f.points)
            if (!p.dominated && std::isfinite(p.commandNoise) && std::isfinite(p.row.nominal))
                pts.push_back(&p);
        std::sort(pts.begin(), pts.end(),
                  [](const FrontPoint* a, const FrontPoint* b) { return a->commandNoise < b->commandNoise; });
        Curve nominal, p95;
        nominal.label = p95.label = f.controller;
        nominal.color = p95.color = seriesColor(f.controller, index++);
        nominal.width = p95.width = 2.0;
        // A front of one point (its quietest tuning dominates the rest) is
        // drawn as a small cross, a polyline through the point.
        const auto add = [](Curve& c, double x, double y, bool alone) {
            if (!alone) {
                c.x.push_back(x);
                c.y.push_back(y);
                return;
            }
            for (const auto& [dx, dy] :
                 {std::pair{0.94, 1.0}, {1.06, 1.0}, {1.0, 1.0}, {1.0, 0.97}, {1.0, 1.03}}) {
                c.x.push_back(x * dx);
                c.y.push_back(y * dy);
            }
        };
        for (const FrontPoint* p : pts) {
            add(nominal, 1e6 * p->commandNoise, p->row.nominal, pts.size() == 1);
            if (std::isfinite(p->row.heldOutP95))
                add(p95, 1e6 * p->commandNoise, p->row.heldOutP95, pts.size() == 1);
        }
        top.curves.push_back(nominal);
        bottom.curves.push_back(p95);
    }
    top.legend = LegendPlace::TopRight;
    bottom.legend = LegendPlace::TopRight;
    Figure fig;
    fig.height = 800;
    fig.axes = {top, bottom};
    stackAxes(fig);
    return writeFigureFiles(fig, dir + "/pareto");
}

ParetoResult paretoOfJson(const std::string& path) {
    const nlohmann::ordered_json j = readJsonFile(path);
    if (!j.contains("fronts") || j.value("command", "") != "pareto")
        throw std::runtime_error(path + ": not a pareto.json (no fronts)");
    const auto number = [](const nlohmann::ordered_json& v) { return v.is_number() ? v.get<double>() : NAN; };
    ParetoResult r;
    r.runCase = caseCommandOf(j.at("case").get<std::string>(), "case");
    r.objective = j.at("objective").get<std::string>();
    r.metric = j.at("metric").get<std::string>();
    r.heldOut = j.at("held_out").get<long>();
    for (const auto& f : j.at("fronts")) {
        ParetoFront front;
        front.controller = f.at("controller").get<std::string>();
        for (const auto& p : f.at("points")) {
            FrontPoint q;
            q.bound = p.at("bound").get<std::string>();
            q.commandNoise = number(p.at("command_noise_rms"));
            q.phaseMarginDeg = number(p.at("phase_margin_deg"));
            q.row.nominal = number(p.at("nominal"));
            q.row.heldOutP95 = number(p.at("held_out_p95"));
            q.dominated = p.at("dominated").get<bool>();
            front.points.push_back(q);
        }
        r.fronts.push_back(std::move(front));
    }
    return r;
}

}  // namespace vrths
