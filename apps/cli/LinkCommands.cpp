#include "LinkCommands.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "RunSupport.h"
#include "apps/runs/LinkRuns.h"
#include "controllers/loop/Interrupt.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

RunOutput runOutputOf(const CommandLine& cl) {
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = pluginHeader(cl);
    return out;
}

/// Prints the endpoint (the first line) and `hint` (how a peer connects, when
/// not empty), then waits for the peer; false, having said so, when
/// SIGINT/SIGTERM came first (nothing is written then). With a wait bound
/// (`timeoutKey`'s value > 0 s), no peer by then is an error naming the key.
template <class Server>
bool announceAndAccept(Server& server, const char* peer, const std::string& hint = "", double timeout = 0,
                       const char* timeoutKey = "") {
    std::printf("listening on %s\n", server.endpoint().text().c_str());
    if (!hint.empty()) std::printf("%s\n", hint.c_str());
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    const auto expired = [&] {
        return timeout > 0 &&
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= timeout;
    };
    if (server.accept([&] { return interruptSignal() != 0 || expired(); })) return true;
    if (interruptSignal() == 0)
        throw std::runtime_error(std::string("serve: ") + peer + " did not connect within " + timeoutKey +
                                 " = " + formatExact(timeout) + " s (nothing written)");
    std::fprintf(stderr, "vrths: serve: %s before %s connected (nothing written)\n",
                 signalName(interruptSignal()).c_str(), peer);
    return false;
}

/// The client's line that connects to this server: OpenSees's GenericClient
/// element (element variant; one node and degree of freedom per table) or
/// OpenFresco's ShadowSite (site variant).
std::string openFrescoClientLine(const Endpoint& e, const OpenFrescoParams& p, size_t tables) {
    const std::string udp = e.scheme == "udp" ? " -udp" : "";
    if (p.variant == OpenFrescoVariant::Site)
        return "OpenFresco: expSite ShadowSite " + std::to_string(p.tag) + " \"" + e.host + "\" " +
               std::to_string(e.port) + udp;
    std::string nodes, dofs;
    for (size_t j = 0; j < tables; ++j) {
        nodes += " " + std::to_string(j + 2);
        dofs += " -dof 1";
    }
    return "OpenSees:   element genericClient 1 -node" + nodes + dofs + " -server " + std::to_string(e.port) +
           " " + e.host + udp;
}

/// What a split run prints at its end (both sides), and its exit status.
ExitStatus reportSide(const char* side, const RunResult& r, const std::string& dir) {
    const auto& link = r.metrics.json().at("link");
    if (r.status != RunStatus::Ok) {
        std::fprintf(stderr, "vrths: %s stopped (%s): %s (recorded samples kept in %s)\n", side,
                     statusName(r.status), r.message.c_str(), dir.c_str());
        return r.exitStatus();
    }
    // The link's own figures: the round trip (timed on the table's side), the
    // targets the table held for want of one in time and those that came too
    // late (stale); the substructure's samples computed on held measurements (lost).
    std::string figures;
    if (link.contains("round_trip_s")) {
        const auto micro = [&link](const char* q) {
            return threeDigits(1e6 * numberOf(link.at("round_trip_s").at(q)));
        };
        figures += ", round trip p50 " + micro("p50") + " us, p99 " + micro("p99") + " us";
    }
    const bool table = link.contains("targets_accepted");
    figures += table ? ", targets held " + std::to_string(link.at("held").get<long>()) + ", late " +
                           std::to_string(link.at("stale").get<long>())
                     : ", samples on held measurements " + std::to_string(link.at("lost").get<long>()) +
                           ", late messages " + std::to_string(link.at("stale").get<long>());
    std::printf("%s: %ld samples over the link (%s)%s%s, %ld datagrams sent, %ld received -> %s\n", side,
                r.run.samples, link.at("mode").get<std::string>().c_str(), figures.c_str(),
                pacingSummary(r.metrics.json()).c_str(), link.at("sent").get<long>(),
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
    // Checked before the socket is bound.
    OpenFrescoServer::Specimen specimen = openFrescoSpecimenOf(c);
    const size_t tables = specimen.tables();
    for (const auto& w : c.warnings()) warn(w);
    OpenFrescoServer server(parseEndpoint(cl.listen, "listen", {"tcp", "udp"}),
                            OpenFrescoParams::fromConfig(cl.config), linkParams, std::move(specimen),
                            c.engine().samplePeriod());
    const OpenFrescoParams fresco = OpenFrescoParams::fromConfig(cl.config);
    if (!announceAndAccept(server, "an OpenFresco client",
                           openFrescoClientLine(server.endpoint(), fresco, tables), fresco.acceptTimeout,
                           "openfresco.accept_timeout"))
        return exitStatusFor(RunStatus::Interrupted);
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
    // Checked before the socket is bound.
    TableLink::Offer offer = tableOfferOf(c);
    for (const auto& w : c.warnings()) warn(w);
    TableLink link(parseEndpoint(cl.listen, "listen", {"udp"}), LinkParams::fromConfig(cfg),
                   std::move(offer));
    const std::unique_ptr<ReferenceSource> preview = tablePreviewOf(c);  // before the handshake
    link.setPreview(preview.get());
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
