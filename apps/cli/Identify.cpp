#include "Identify.h"

#include <cmath>
#include <cstdio>

#include "RunSupport.h"
#include "apps/identify/Identification.h"
#include "apps/runs/Excitation.h"
#include "apps/runs/RunDefaults.h"

namespace vrths {

ExitStatus exciteCommand(const CommandLine& cl) {
    const ExcitationKind kind = excitationKindOf(cl.signal);
    const Config& cfg = cl.config;  // open loop, bare table unless given (the command table's defaults)
    const ExcitationParams p = ExcitationParams::fromConfig(cfg);
    const Case c = Case::chirp(excitationCaseConfig(cfg));  // validates everything before writing
    for (const auto& w : c.warnings()) warn(w);
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = excitationConfigHeader(kind) + pluginHeader(cl);
    Progress progress;
    const RunResult r = runExcitation(cfg, kind, out, progress.callback());
    progress.finish();
    if (r.status != RunStatus::Ok) return reportStop("excite", r, out.dir);
    std::printf(
        "excite %s: %.3g-%.3g Hz, amplitude %.3g mm, controller %s, specimen %s, %s engine, %ld samples, "
        "%.2f s wall -> %s/timeseries.csv\n",
        excitationName(kind), p.f0, p.f1, 1e3 * p.amplitude, c.controllerName().c_str(),
        c.plant().hasSpecimen() ? "on" : "off", r.run.stats.engine.c_str(), long(r.series().rows()),
        r.run.stats.wallSeconds, out.dir.c_str());
    return kExitOk;
}

namespace {

/// One fit: its title, each parameter with its standard error and change from the start, the fits.
void printFit(const char* title, int iterations, bool converged, const std::vector<IdentifiedValue>& values,
              const std::vector<ChannelFit>& fits) {
    std::printf("%s (output error, %d iterations%s):\n", title, iterations,
                converged ? "" : ", NOT converged");
    for (const auto& v : values)
        std::printf("  %-14s %14.6g +- %-10.3g [%s]  (start %.6g, %+.2f %%)\n", v.name.c_str(), v.value,
                    v.stdError, v.unit.c_str(), v.start, 100 * (v.value / v.start - 1));
    std::printf("  fit:");
    for (const auto& f : fits) std::printf(" %s %.3f %%", f.channel.c_str(), f.percent);
    std::printf("\n");
}

}  // namespace

ExitStatus identifyCommand(const CommandLine& cl) {
    if (cl.data.empty()) throw ConfigError("data", "", "vrths identify needs --data FILE.csv (a recording)");
    const ColumnMap columns = ColumnMap::parse(cl.columns, cl.units);
    const Recording rec = readRecording(cl.data, columns);
    checkModelChoice(rec, cl.model);
    std::fprintf(stderr, "identify: %zu samples at %.6g s, fitting %s ...\n", rec.size(), rec.Ts,
                 cl.model.c_str());
    const Identification id = identify(rec, columns, cl.model, cl.config);
    const std::string dir = outputDir(cl);
    prepareOutputDir(dir);
    const std::vector<std::string> files = writeIdentification(id, dir);
    std::printf("identify %s: %zu samples, T_s %.6g s (columns %s)\n", cl.data.c_str(), rec.size(), rec.Ts,
                columns.describe().c_str());
    if (id.eq5) {
        const Eq5Identification& e = *id.eq5;
        printFit("Eq. 5", e.iterations, e.converged, e.parameters, e.fits);
        std::printf("  poles [rad/s]:");
        for (const auto& p : e.poles) std::printf(" %.4g%+.4gj", p.real(), p.imag());
        const ResponseDeviation d = eq5Deviation(e.model, id.h1, 10.0);
        std::printf(
            "\n  DC gain %.5f, bandwidth %.3f Hz; against the H1 estimate up to 10 Hz: %.3f dB, %.2f deg\n",
            e.dcGain, e.bandwidthHz, d.maxDb, d.maxDeg);
    }
    if (id.eq13) {
        const Eq13Identification& e = *id.eq13;
        printFit("Eq. 13, bare table", e.iterations, e.converged, e.parameters, e.fits);
    }
    std::printf("%.2f s wall ->", id.wallSeconds);
    for (const auto& f : files) std::printf(" %s", f.c_str());
    std::printf("\n");
    const std::vector<std::string> problems = identificationProblems(id);
    if (problems.empty()) return kExitOk;
    for (const auto& p : problems) std::fprintf(stderr, "vrths: identify: %s\n", p.c_str());
    std::fprintf(
        stderr,
        "vrths: identify: not a usable table model: %s/identified.ini not written (the values are in "
        "identified.rejected.ini; check --columns, --units and the record)\n",
        dir.c_str());
    return kExitStopped;
}

}  // namespace vrths
