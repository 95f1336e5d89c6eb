#include "TuneFigure.h"

#include <algorithm>
#include <cmath>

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
        for (const FrontPoint* p : pts) {
            nominal.x.push_back(1e6 * p->commandNoise);
            nominal.y.push_back(p->row.nominal);
            if (std::isfinite(p->row.heldOutP95)) {
                p95.x.push_back(1e6 * p->commandNoise);
                p95.y.push_back(p->row.heldOutP95);
            }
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

}  // namespace vrths
