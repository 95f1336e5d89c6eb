#include "TuneFigure.h"

#include "render/Figures.h"

namespace vrths {

std::vector<std::string> writeTuneConvergence(const TuneResult& r, const std::string& dir) {
    std::vector<double> objective;
    for (const auto& e : r.evaluations) objective.push_back(e.objective);
    const std::string label = r.metric == r.objective ? r.objective : r.objective + " (" + r.metric + ")";
    return writeFigureFiles(tuneConvergenceFigure(objective, label, r.controller), dir + "/convergence");
}

}  // namespace vrths
