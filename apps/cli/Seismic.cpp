#include "Seismic.h"

#include <cstdio>

#include "RunSupport.h"
#include "apps/runs/Run.h"
#include "apps/runs/Seismic.h"

namespace vrths {

ExitStatus seismicCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;
    const SeismicParams params = SeismicParams::fromConfig(cfg);
    SeismicRunOptions options;
    options.rateHz = cfg.getReal("control.rate_hz");
    const SeismicRun run = runIdealSeismic(params, options);  // every input read before anything is written
    const JsonObject metrics = seismicMetricsJson(run, params, options);
    const std::string dir = outputDir(cl);
    prepareOutputDir(dir, {"config.ini", "timeseries.csv", "metrics.json"});
    writeFileAtomically(dir + "/config.ini", pluginHeader(cl) + cfg.toIni());
    run.series.writeCsv(dir + "/timeseries.csv");
    metrics.write(dir + "/metrics.json");
    std::printf(
        "seismic %s x %g, partition %s, ideal actuator (force after %d sample), %.0f Hz, %zu samples:\n",
        params.record.c_str(), params.intensity, params.partition.c_str(), options.forceDelay, options.rateHz,
        run.series.rows());
    std::printf("  J1 %.4f ms", run.J[0]);
    for (size_t j = 1; j < run.J.size(); ++j) std::printf("  J%zu %.4f %%", j + 1, run.J[j]);
    std::printf("\n  -> %s/metrics.json\n", dir.c_str());
    return kExitOk;
}

}  // namespace vrths
