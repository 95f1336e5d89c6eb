#include "Runs.h"

#include <unistd.h>

#include <cstdio>
#include <optional>

#include "RenderCommands.h"
#include "RunSupport.h"
#include "apps/runs/Robustness.h"
#include "models/Metrics.h"

namespace vrths {

namespace {

int reportStop(const RunResult& r, const std::string& dir) {
    std::fprintf(stderr, "vrths: %s stopped at t = %.4f s (%s): %s (recorded samples kept in %s)\n",
                 r.command.c_str(), r.run.stats.simulatedTime, r.run.stats.status.c_str(),
                 r.run.stats.message.c_str(), dir.c_str());
    return exitStatusFor(r.run.stats.status);
}

/// Runs a case into the command's output directory with progress on stderr.
RunResult runInto(const Case& c, const CommandLine& cl, const std::string& dir) {
    for (const auto& w : c.warnings()) warn(w);
    RunOutput out;
    out.dir = dir;
    out.configHeader = pluginHeader(cl);
    Progress progress;
    RunResult r = c.run(out, progress.callback());
    progress.finish();
    return r;
}

}  // namespace

int listControllersCommand(const CommandLine&) {
    for (const auto& c : ControllerRegistry::instance().all())
        std::printf("%-12s %s\n", c.name.c_str(), c.description.c_str());
    std::printf("%-12s %s\n", kStandardController,
                "(vbi only) the standard RTHS model: table transfer function 1, wheel set on the track");
    std::printf("%-12s %s\n", kStandardSampledController,
                "(vbi only, reference engine) ideal table with the sampled RTHS coupling of the bridge");
    return kExitOk;
}

int designCommand(const CommandLine& cl) {
    std::printf("%s\n", designOf(cl.config).str().c_str());
    return kExitOk;
}

int runChirpCommand(const CommandLine& cl) {
    const Case c = Case::chirp(cl.config);  // validates everything before writing anything
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output
    const std::string dir = outputDir(cl);
    const RunResult r = runInto(c, cl, dir);
    if (r.status != "ok") return reportStop(r, dir);
    const TrackingErrors e =
        trackingErrors(r.series(), c.engine().samplePeriod(), c.config().getReal("metrics.max_lag"));
    std::printf("chirp %s/%s: J1 %.2f ms, J2 %.2f %%, J3 %.2f %%, %ld samples, %.2f s wall -> %s\n",
                c.controllerName().c_str(), r.run.stats.engine.c_str(), e.J1, e.J2, e.J3,
                long(r.series().rows()), r.run.stats.wallSeconds, dir.c_str());
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

int runVbiCommand(const CommandLine& cl) {
    const Case c = Case::vbi(cl.config, cl.compareStandard);
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output
    const std::string dir = outputDir(cl);
    const RunResult r = runInto(c, cl, dir);
    if (r.run.stats.status != "ok") return reportStop(r, dir);
    if (r.status != "ok") {
        std::fprintf(stderr, "vrths: the standard model for --compare-standard stopped (%s)\n",
                     r.status.c_str());
        return r.exitStatus();
    }
    const TimeSeries& ts = r.series();
    std::printf("vbi %s/%s: %.0f km/h, %ld samples, max midspan %.3f mm, %.2f s wall -> %s\n",
                c.controllerName().c_str(), r.run.stats.engine.c_str(), c.config().getReal("run.speed_kmh"),
                long(ts.rows()), ts.rows() ? 1e3 * maxAbs(ts.get("midspan_1")) : 0.0, r.run.stats.wallSeconds,
                dir.c_str());
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

int runRobustnessCommand(const CommandLine& cl) {
    Config cfg = cl.config;
    if (!cl.givenKeys.count("engine")) cfg.set("engine", "reference");  // fast by default
    const CaseCommand runCase = cl.runCase == "vbi" ? CaseCommand::Vbi : CaseCommand::Chirp;
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = "# vrths robustness --samples " + std::to_string(cl.samples) + " --case " +
                       cl.runCase + "\n" + pluginHeader(cl);
    const bool tty = isatty(2);
    const RobustnessResult r = runRobustness(cfg, runCase, cl.samples, out, [tty](long i, long n) {
        if (tty && i % 10 == 0) std::fprintf(stderr, "robustness: %ld / %ld\n", i, n);
    });
    for (const auto& w : r.warnings) warn(w);
    const SpreadParams& spreads = r.spreads;
    std::printf("robustness: %s, %s (specimen %s), %ld perturbed plants, %s engine, run.seed %lu\n",
                r.controller.c_str(),
                runCase == CaseCommand::Vbi ? "vehicle-bridge vs standard model" : "chirp",
                r.specimen ? "on" : "off", r.draws, r.engine.c_str(), r.seed);
    std::printf(
        "spreads (uniform +-): bulk modulus %g, platen mass %g, leakage %g, valve gain %g, vehicle masses "
        "%g, stiffnesses %g, dampings %g\n",
        spreads.bulkModulus, spreads.platenMass, spreads.leakage, spreads.valveGain, spreads.vehicleMasses,
        spreads.vehicleStiffnesses, spreads.vehicleDampings);
    std::printf("%-22s %10s %10s %10s %10s\n", "metric", "nominal", "median", "p95", "worst");
    for (const RobustnessRow& row : r.rows)
        std::printf("%-22s %10.3f %10.3f %10.3f %10.3f\n", row.label, row.nominal, row.s.median, row.s.p95,
                    row.s.worst);
    std::printf("interlock trips: %ld of %ld", r.trips, r.draws);
    for (const auto& [reason, n] : r.tripReasons) std::printf(" (%s: %ld)", reason.c_str(), n);
    std::printf("\n-> %s (%.1f s wall)\n", out.dir.c_str(), r.wallSeconds);
    if (r.status != "ok")
        std::fprintf(stderr,
                     "vrths: robustness interrupted after %ld of %ld samples (results so far kept in %s)\n",
                     r.draws, cl.samples, out.dir.c_str());
    return r.exitStatus();
}

}  // namespace vrths
