#include "Seismic.h"

#include <cstdio>

#include "RunSupport.h"
#include "apps/runs/Run.h"
#include "apps/runs/Seismic.h"

namespace vrths {

namespace {

void printCriteria(const BenchmarkCriteria& J, const std::string& dir) {
    std::printf("  J1 %.4f ms", J[0]);
    for (size_t j = 1; j < J.size(); ++j) std::printf("  J%zu %.4f %%", j + 1, J[j]);
    std::printf("\n  -> %s/metrics.json\n", dir.c_str());
}

}  // namespace

ExitStatus seismicCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    const Case c(CaseCommand::Seismic, cfg);  // validates everything before writing
    const SeismicParams params = seismicParamsOf(cfg);
    for (const auto& w : c.warnings()) warn(w);
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = (c.hasLoop() ? "# vrths seismic\n" : "") + pluginHeader(cl);
    Progress progress;
    const RunResult r = c.run(out, progress.callback());
    progress.finish();
    if (r.status != RunStatus::Ok) return reportStop("seismic", r, out.dir);
    if (!c.hasLoop()) {
        std::printf(
            "seismic %s x %g, partition %s, ideal actuator (force after %d sample), %.0f Hz, %zu samples:\n",
            params.record.c_str(), params.intensity, params.partition.c_str(), SeismicRunOptions{}.forceDelay,
            cfg.getReal("control.rate_hz"), r.series().rows());
    } else {
        std::printf(
            "seismic %s x %g, partition %s, controller %s on actuator.model %s, specimen spring, %s engine, "
            "%.0f Hz, %ld samples, %.2f s wall:\n",
            params.record.c_str(), params.intensity, params.partition.c_str(), c.controllerName().c_str(),
            cfg.getString("actuator.model").c_str(), r.run.stats.engine.c_str(), c.engine().rateHz,
            long(r.series().rows()), r.run.stats.wallSeconds);
    }
    printCriteria(benchmarkOf(r.metrics), out.dir);
    return kExitOk;
}

}  // namespace vrths
