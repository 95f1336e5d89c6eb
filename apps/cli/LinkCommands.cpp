#include "LinkCommands.h"

#include <cstdio>
#include <utility>

#include "RunSupport.h"
#include "apps/runs/LinkRuns.h"
#include "controllers/loop/Interrupt.h"

namespace vrths {

namespace {

RunOutput runOutputOf(const CommandLine& cl) {
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = pluginHeader(cl);
    return out;
}

/// Prints the endpoint (the first line) and waits for the peer; false, having
/// said so, when SIGINT/SIGTERM came first (nothing is written then).
template <class Server>
bool announceAndAccept(Server& server, const char* peer) {
    std::printf("listening on %s\n", server.endpoint().text().c_str());
    std::fflush(stdout);
    if (server.accept([] { return interruptSignal() != 0; })) return true;
    std::fprintf(stderr, "vrths: serve: %s before %s connected (nothing written)\n",
                 signalName(interruptSignal()).c_str(), peer);
    return false;
}

/// What a split run prints at its end (both sides), and its exit status.
ExitStatus reportSide(const char* side, const RunResult& r, const std::string& dir) {
    const auto& link = r.metrics.json().at("link");
    if (r.status != RunStatus::Ok) {
        std::fprintf(stderr, "vrths: %s stopped (%s): %s (recorded samples kept in %s)\n", side,
                     statusName(r.status), r.message.c_str(), dir.c_str());
        return r.exitStatus();
    }
    std::printf("%s: %ld samples over the link (%s), %ld datagrams sent, %ld received -> %s\n", side,
                r.run.samples, link.at("mode").get<std::string>().c_str(), link.at("sent").get<long>(),
                link.at("received").get<long>(), dir.c_str());
    return kExitOk;
}

/// `vrths serve --protocol openfresco`: the chirp case's table driven by an OpenFresco client.
ExitStatus serveOpenFresco(const CommandLine& cl) {
    const LinkParams linkParams = LinkParams::fromConfig(cl.config);
    if (linkParams.mode != LinkMode::Lockstep)
        throw ConfigError("link.mode", nameOf(kLinkModes, linkParams.mode),
                          "an OpenFresco client has no clock of the table's: lockstep only (pace the table "
                          "with realtime = on)");
    const Case c = Case::chirp(cl.config);
    // Checked before the socket is bound (the car is refused here).
    OpenFrescoServer::Specimen specimen = openFrescoSpecimenOf(c);
    for (const auto& w : c.warnings()) warn(w);
    OpenFrescoServer server(parseEndpoint(cl.listen, "listen", {"tcp", "udp"}),
                            OpenFrescoParams::fromConfig(cl.config), linkParams, std::move(specimen),
                            c.engine().samplePeriod());
    if (!announceAndAccept(server, "an OpenFresco client")) return exitStatusFor(RunStatus::Interrupted);
    const RunOutput out = runOutputOf(cl);
    Progress progress;
    const RunResult r = runOpenFrescoServer(c, server, out, progress.callback());
    progress.finish();
    if (r.status != RunStatus::Ok) {
        std::fprintf(stderr, "vrths: serve (openfresco) stopped (%s): %s (recorded samples kept in %s)\n",
                     statusName(r.status), r.message.c_str(), out.dir.c_str());
        return r.exitStatus();
    }
    std::printf("serve (openfresco, %s variant): %ld samples, %s -> %s\n",
                nameOf(kOpenFrescoVariants, OpenFrescoParams::fromConfig(cl.config).variant), r.run.samples,
                r.message.empty() ? "to the run's end" : r.message.c_str(), out.dir.c_str());
    return kExitOk;
}

}  // namespace

ExitStatus serveCommand(const CommandLine& cl) {
    if (cl.listen.empty())
        throw ConfigError("listen", "",
                          "vrths serve needs --listen udp://HOST:PORT (openfresco: tcp:// or udp://)");
    if (cl.protocol == "openfresco") return serveOpenFresco(cl);
    Config cfg = cl.config;
    // A realtime link paces the table at its clock.
    if (LinkParams::fromConfig(cfg).mode == LinkMode::Realtime) cfg.set("realtime", "on");
    const Case c = Case::vbi(cfg);
    // Checked before the socket is bound (the car is refused here).
    TableLink::Offer offer = tableOfferOf(c);
    for (const auto& w : c.warnings()) warn(w);
    TableLink link(parseEndpoint(cl.listen, "listen", {"udp"}), LinkParams::fromConfig(cfg),
                   std::move(offer));
    if (!announceAndAccept(link, "a substructure")) return exitStatusFor(RunStatus::Interrupted);
    const RunOutput out = runOutputOf(cl);
    Progress progress;
    const RunResult r = runTableSide(c, link, out, progress.callback());
    progress.finish();
    for (size_t i = c.warnings().size(); i < r.warnings.size(); ++i) warn(r.warnings[i]);
    return reportSide("serve", r, out.dir);
}

ExitStatus vbiLinkCommand(const CommandLine& cl) {
    if (cl.compareStandard)
        throw ConfigError("compare-standard", "on",
                          "the substructure side has no table to compare (--link runs the bridge only)");
    const Case c = Case::vbi(cl.config);
    checkSubstructureCase(c);  // before the socket is opened
    SubstructureLink link(parseEndpoint(cl.link, "link", {"udp"}), LinkParams::fromConfig(cl.config));
    const RunOutput out = runOutputOf(cl);
    Progress progress;
    const RunResult r = runSubstructureSide(c, link, out, progress.callback());
    progress.finish();
    return reportSide("vbi --link", r, out.dir);
}

}  // namespace vrths
