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

ExitStatus idealSeismic(const CommandLine& cl, const SeismicParams& params) {
    const Config& cfg = cl.config;
    SeismicRunOptions options;
    options.rateHz = cfg.getReal("control.rate_hz");
    SeismicRun run = runIdealSeismic(params, options);  // every input read before anything is written
    const BenchmarkCriteria J = run.J;
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = pluginHeader(cl);
    const RunResult r = idealSeismicResult(std::move(run), params, options, cfg, out);
    std::printf(
        "seismic %s x %g, partition %s, ideal actuator (force after %d sample), %.0f Hz, %zu samples:\n",
        params.record.c_str(), params.intensity, params.partition.c_str(), options.forceDelay, options.rateHz,
        r.series().rows());
    printCriteria(J, out.dir);
    return kExitOk;
}

}  // namespace

ExitStatus seismicCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    const SeismicParams params = seismicParamsOf(cfg);
    if (params.actuator == "ideal") return idealSeismic(cl, params);
    const Case c = Case::chirp(seismicCaseConfig(cfg, params));  // validates everything before writing
    for (const auto& w : c.warnings()) warn(w);
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = "# vrths seismic\n" + pluginHeader(cl);
    Progress progress;
    const SeismicLoopRun run = runSeismicLoop(cfg, out, progress.callback());
    progress.finish();
    const RunResult& r = run.result;
    if (r.status != RunStatus::Ok) return reportStop("seismic", r, out.dir);
    std::printf(
        "seismic %s x %g, partition %s, controller %s on actuator.model %s, specimen spring, %s engine, "
        "%.0f Hz, %ld samples, %.2f s wall:\n",
        params.record.c_str(), params.intensity, params.partition.c_str(), c.controllerName().c_str(),
        cfg.getString("actuator.model").c_str(), r.run.stats.engine.c_str(), 1.0 / run.Ts,
        long(r.series().rows()), r.run.stats.wallSeconds);
    printCriteria(run.J, out.dir);
    return kExitOk;
}

}  // namespace vrths
