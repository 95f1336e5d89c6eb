// The link between the substructures (docs/LINK.md): `vrths serve` (the
// table) and `vrths vbi --link` (the bridge) as two processes on 127.0.0.1.
//   - lockstep: the two processes give the in-process run bit for bit
//     (timeseries.csv and metrics.json), and the substructure's directory
//     holds the bridge's columns of the in-process run;
//   - realtime at 1 kHz: paced, completes, reports its latency figures
//     (the bookkeeping is asserted, not the latencies);
//   - a peer killed with SIGKILL: the other side's watchdog stops it (exit
//     3, whole rows kept) within link.timeout + 0.1 s of its peer's last
//     message, on its own clock (the one timed bound, the issue's); the
//     time from the kill to its exit, seen from outside on a loaded
//     machine, is printed and bounded only against a hang;
//   - a substructure written here from the protocol's description (not from
//     vrths's encoder) sends malformed, oversized, reordered, wrong-count and
//     wrong-version messages: each is counted and the run survives; a wrong
//     version at the handshake is refused with a reason.
// Every process is bounded in time (killed after a generous limit) and in
// messages (the run's samples).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include "SafetySupport.h"
#include "ServeSupport.h"
#include "SummarySupport.h"
#include "TestSupport.h"
#include "apps/cli/Process.h"
#include "apps/link/LinkChannel.h"
#include "apps/link/LinkProtocol.h"
#include "apps/link/LinkSession.h"
#include "apps/link/SubstructureLink.h"
#include "models/Json.h"
#include "models/Text.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

const char* kVbi = " --controller drc --engine simbody";  // the default bridge, train and speed

/// The two sides of a split vbi, started with `args` on both: serve into
/// dir/serve, then vbi --link to its port into dir/substructure (logs dir/link.*).
struct Split {
    Child serve, link;
};
Split startSplit(const std::string& dir, const std::string& args) {
    Split s;
    s.serve = start("serve --listen udp://127.0.0.1:0" + args + " --out " + dir + "/serve", dir + "/serve");
    const int port = listeningPort(s.serve);
    s.link =
        start("vbi --link udp://127.0.0.1:" + std::to_string(port) + args + " --out " + dir + "/substructure",
              dir + "/link");
    return s;
}

/// Runs the split vbi (serve + vbi --link, `extra` on both) into dir/serve and
/// dir/substructure; both sides end with 0.
void runSplit(const std::string& dir, const std::string& extra) {
    fs::create_directories(dir);
    const Split split = startSplit(dir, std::string(kVbi) + extra);
    const int linkStatus = finish(split.link);
    const int serveStatus = finish(split.serve);
    ASSERT_EQ(serveStatus, 0) << slurp(dir + "/serve.err");
    ASSERT_EQ(linkStatus, 0) << slurp(dir + "/link.err");
}

/// serve of drc on the reference engine on a free UDP port, `extra` added,
/// into `out` (its stdout and stderr to out.out and out.err).
Child startDrcServe(const std::string& extra, const std::string& out) {
    return start(
        "serve --listen udp://127.0.0.1:0 --engine reference --controller drc" + extra + " --out " + out,
        out);
}

nlohmann::ordered_json metricsOf(const std::string& dir) { return parseJson(slurp(dir + "/metrics.json")); }

/// The table's run in dir/serve is the in-process one in dir/inproc: the
/// same rows byte for byte, every metric but the timings the same, and
/// "link" its only metric more.
void expectServedIsInProcess(const std::string& dir) {
    EXPECT_EQ(slurp(dir + "/serve/timeseries.csv"), slurp(dir + "/inproc/timeseries.csv"));
    const auto served = metricsOf(dir + "/serve"), inproc = metricsOf(dir + "/inproc");
    for (const auto& [key, value] : inproc.items()) {
        if (key == "wall_time_s" || key == "real_time_factor") continue;  // the only timings
        EXPECT_EQ(served.at(key), value) << key;
    }
    for (const auto& [key, value] : served.items())
        if (key != "link") EXPECT_TRUE(inproc.contains(key)) << key;
}

// --- a substructure written from docs/LINK.md --------------------------------------

/// Little-endian writers and readers, written here from the table in docs/LINK.md.
void putLe(std::vector<unsigned char>& b, uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<unsigned char>((v >> (8 * i)) & 0xff));
}
uint64_t getLe(const unsigned char* p, int n) {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
void putF64(std::vector<unsigned char>& b, double d) {
    uint64_t u;
    std::memcpy(&u, &d, 8);
    putLe(b, u, 8);
}
double getF64(const unsigned char* p) {
    const uint64_t u = getLe(p, 8);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
}

/// magic, version, type, seq, count, sample, timestamp, payload.
std::vector<unsigned char> datagram(int version, int type, uint32_t seq, long sample,
                                    const std::vector<double>& values, const std::string& text = "") {
    std::vector<unsigned char> b{'V', 'R', 'T', 'L'};
    putLe(b, uint64_t(version), 2);
    putLe(b, uint64_t(type), 2);
    putLe(b, seq, 4);
    putLe(b, text.empty() ? values.size() : text.size(), 4);
    putLe(b, uint64_t(int64_t(sample)), 8);
    putF64(b, 0.0);
    for (double v : values) putF64(b, v);
    b.insert(b.end(), text.begin(), text.end());
    return b;
}

struct Received {
    int version = 0, type = 0;
    long sample = 0;
    std::vector<double> values;
    std::string text;
};

/// A UDP socket on 127.0.0.1 that sends to one peer and reads the datagrams
/// of docs/LINK.md: what the test substructure and the test table share.
class TestPeer {
public:
    TestPeer() : m_fd(::socket(AF_INET, SOCK_DGRAM, 0)) {}
    TestPeer(const TestPeer&) = delete;
    TestPeer& operator=(const TestPeer&) = delete;
    ~TestPeer() { ::close(m_fd); }
    void send(const std::vector<unsigned char>& b) {
        ::sendto(m_fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&m_peer), sizeof m_peer);
    }
    uint32_t nextSeq() { return m_seq++; }

protected:
    /// The next datagram within `timeout` s, decoded by the table of docs/LINK.md;
    /// with `adoptSender` its sender becomes the peer.
    std::optional<Received> receiveWithin(double timeout, bool adoptSender) {
        pollfd p{m_fd, POLLIN, 0};
        if (::poll(&p, 1, int(timeout * 1000)) <= 0) return std::nullopt;
        unsigned char buf[9000];
        socklen_t n = sizeof m_peer;
        const ssize_t got =
            adoptSender ? ::recvfrom(m_fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&m_peer), &n)
                        : ::recv(m_fd, buf, sizeof buf, 0);
        if (got < 32) return std::nullopt;
        Received r;
        r.version = int(getLe(buf + 4, 2));
        r.type = int(getLe(buf + 6, 2));
        const size_t count = size_t(getLe(buf + 12, 4));
        r.sample = long(int64_t(getLe(buf + 16, 8)));
        if (r.type == 4 || r.type == 5)
            for (size_t i = 0; i < count; ++i) r.values.push_back(getF64(buf + 32 + 8 * i));
        else
            r.text.assign(reinterpret_cast<const char*>(buf + 32), count);
        return r;
    }

    int m_fd = -1;
    sockaddr_in m_peer{};

private:
    uint32_t m_seq = 0;
};

/// A substructure written here from docs/LINK.md: it sends to the table's port.
class TestSubstructure : public TestPeer {
public:
    explicit TestSubstructure(int port) {
        m_peer.sin_family = AF_INET;
        m_peer.sin_port = htons(uint16_t(port));
        ::inet_pton(AF_INET, "127.0.0.1", &m_peer.sin_addr);
    }
    /// The next datagram within `timeout` s, decoded by the table of docs/LINK.md.
    std::optional<Received> receive(double timeout = 5) { return receiveWithin(timeout, false); }
};

}  // namespace

TEST(Link, LockstepTwoProcessVbiEqualsTheInProcessRunBitForBit) {
    const std::string dir = tempPath("link_lockstep");
    ASSERT_NO_FATAL_FAILURE(runSplit(dir, ""));
    std::string err;
    ASSERT_EQ(runVrths(std::string("vbi") + kVbi + " --out " + dir + "/inproc", &err), 0) << err;

    // The table's directory is the in-process run's, byte for byte.
    expectServedIsInProcess(dir);
    const auto served = metricsOf(dir + "/serve"), inproc = metricsOf(dir + "/inproc");
    // The substructure's directory holds the bridge's side of the same run.
    const TimeSeries in = TimeSeries::readCsv(dir + "/inproc/timeseries.csv");
    const TimeSeries sub = TimeSeries::readCsv(dir + "/substructure/timeseries.csv");
    ASSERT_EQ(sub.rows(), in.rows());
    for (const auto& col : sub.columns()) {
        ASSERT_GE(in.column(col), 0) << col << " is no column of the in-process run";
        EXPECT_EQ(sub.get(col), in.get(col)) << col;
    }
    for (const char* col : {"x_ref", "F_I", "midspan_1", "midspan_3", "a_carbody_meas"})
        EXPECT_GE(sub.column(col), 0);
    const auto bridge = metricsOf(dir + "/substructure");
    EXPECT_EQ(bridge.at("status"), "ok");
    EXPECT_EQ(bridge.at("max_midspan_deflection_m"), inproc.at("max_midspan_deflection_m"));
    EXPECT_EQ(bridge.at("max_F_I_N"), inproc.at("max_F_I_N"));
    // Lockstep on loopback: every target came, nothing was counted wrong.
    const auto& link = served.at("link");
    EXPECT_EQ(link.at("targets_accepted").get<long>(), inproc.at("samples").get<long>());
    for (const char* count : {"malformed", "oversized", "wrong_version", "out_of_order", "foreign", "held"})
        EXPECT_EQ(link.at(count).get<long>(), 0) << count;
    std::printf("lockstep link round trip on loopback: p50 %.1f us, p99 %.1f us, max %.1f us\n",
                1e6 * link.at("round_trip_s").at("p50").get<double>(),
                1e6 * link.at("round_trip_s").at("p99").get<double>(),
                1e6 * link.at("round_trip_s").at("max").get<double>());
}

TEST(Link, RealtimeModeAt1kHzCompletesWithItsLatencyFigures) {
    const std::string dir = tempPath("link_realtime");
    // A generous watchdog: a busy machine may hold targets, it must not stop the run.
    ASSERT_NO_FATAL_FAILURE(runSplit(dir, " --link.mode realtime --link.timeout 2"));
    const auto served = metricsOf(dir + "/serve");
    const long samples = served.at("samples").get<long>();
    const auto& rt = served.at("realtime");
    EXPECT_EQ(rt.at("paced_samples").get<long>(), samples);
    EXPECT_EQ(served.at("sample_rate_hz").get<double>(), 1000.0);
    for (const char* q : {"wake_lateness_s", "compute_time_s", "slack_s"})
        for (const char* f : {"p50", "p99", "p99_9", "max"})
            EXPECT_TRUE(rt.at(q).at(f).is_number()) << q << f;
    const auto& link = served.at("link");
    // Every sample either had its target in time or held the last one.
    EXPECT_EQ(link.at("targets_accepted").get<long>() + link.at("held").get<long>(), samples);
    for (const char* f : {"p50", "p99", "max"}) EXPECT_TRUE(link.at("round_trip_s").at(f).is_number()) << f;
    const TimeSeries ts = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
    EXPECT_EQ(long(ts.rows()), samples);
    EXPECT_GE(ts.column("wake_lateness"), 0);
    // The substructure answered every measurement it got; those it never got it computed on the last (lost).
    const auto bridge = metricsOf(dir + "/substructure");
    const TimeSeries sub = TimeSeries::readCsv(dir + "/substructure/timeseries.csv");
    EXPECT_EQ(long(sub.rows()), samples);
    long held = 0;
    for (double h : sub.get("measurement_held")) held += h != 0;
    EXPECT_EQ(bridge.at("link").at("lost").get<long>(), held);
    // Each side's summary prints its link figures as metrics.json holds them:
    // the table's round trip, held and late targets and its pacing; the
    // substructure's samples on held measurements and late messages.
    const auto micro = [](const nlohmann::ordered_json& v) {
        return threeSignificant(1e6 * v.get<double>());
    };
    const std::string serveOut = slurp(dir + "/serve.out");  // after "listening on ..."
    const std::string serveLine = trim(serveOut.substr(serveOut.find('\n')));
    EXPECT_NE(serveLine.find("serve: " + std::to_string(samples) +
                             " samples over the link (realtime), round trip p50 " +
                             micro(link.at("round_trip_s").at("p50")) + " us, p99 " +
                             micro(link.at("round_trip_s").at("p99")) + " us, targets held " +
                             std::to_string(link.at("held").get<long>()) + ", late " +
                             std::to_string(link.at("stale").get<long>()) +
                             ", paced: " + std::to_string(rt.at("overruns").get<long>()) + " overruns, "),
              std::string::npos)
        << serveLine;
    const std::string linkLine = trim(slurp(dir + "/link.out"));
    EXPECT_NE(linkLine.find("vbi --link: " + std::to_string(samples) +
                            " samples over the link (realtime), samples on held measurements " +
                            std::to_string(bridge.at("link").at("lost").get<long>()) + ", late messages " +
                            std::to_string(bridge.at("link").at("stale").get<long>()) + ", "),
              std::string::npos)
        << linkLine;
    std::printf(
        "realtime link at 1 kHz: wake-up lateness p50 %.1f us p99 %.1f us max %.1f us; compute p50 %.1f us "
        "max %.1f us; overruns %ld; round trip p50 %.1f us p99 %.1f us max %.1f us; held %ld of %ld\n",
        1e6 * rt.at("wake_lateness_s").at("p50").get<double>(),
        1e6 * rt.at("wake_lateness_s").at("p99").get<double>(),
        1e6 * rt.at("wake_lateness_s").at("max").get<double>(),
        1e6 * rt.at("compute_time_s").at("p50").get<double>(),
        1e6 * rt.at("compute_time_s").at("max").get<double>(), rt.at("overruns").get<long>(),
        1e6 * link.at("round_trip_s").at("p50").get<double>(),
        1e6 * link.at("round_trip_s").at("p99").get<double>(),
        1e6 * link.at("round_trip_s").at("max").get<double>(), link.at("held").get<long>(), samples);
}

TEST(Link, APeerKilledWithSigkillStopsTheOtherSideByItsWatchdog) {
    constexpr double kTimeout = 0.5;
    const std::string args = std::string(kVbi) + " --link.mode realtime --link.timeout 0.5";
    for (const char* victim : {"substructure", "table"}) {
        SCOPED_TRACE(victim);
        const std::string dir = tempPath(std::string("link_kill_") + victim);
        fs::create_directories(dir);
        const auto [serve, link] = startSplit(dir, args);
        // Mid-run: the realtime run lasts 3.1 s of wall time; kill after 1 s.
        std::this_thread::sleep_for(std::chrono::milliseconds(1000));
        const Child& killed = std::string(victim) == "table" ? serve : link;
        const Child& other = std::string(victim) == "table" ? link : serve;
        const std::string otherDir = dir + (std::string(victim) == "table" ? "/substructure" : "/serve");
        ASSERT_EQ(::kill(killed.pid, SIGKILL), 0);
        const auto killedAt = Clock::now();
        EXPECT_EQ(finish(killed), 128 + SIGKILL);
        const int status = finish(other, 30);
        const double stoppedAfter = secondsSince(killedAt);
        EXPECT_EQ(status, 3) << slurp(other.err);
        // Whole rows kept, the metrics say why.
        const auto m = metricsOf(otherDir);
        // The bound, link.timeout + 0.1 s, on the survivor's own clock: from the
        // last message it had from the killed peer (sent every millisecond until the kill,
        // so no later than the kill) to the moment its loop stopped (the table after its
        // 0.05 s ramp). From outside, the test's polling and the process's exit on a
        // loaded machine come on top: that figure only has a bound against a hang.
        const double silent = m.at("link").at("watchdog").at("peer_silent_s").get<double>();
        EXPECT_LE(silent, kTimeout + 0.1);
        EXPECT_GE(silent, kTimeout);  // the watchdog waits its timeout first
        EXPECT_LT(stoppedAfter, 4 * kTimeout + 1.0);
        std::printf(
            "%s killed: the other side's loop stopped %.3f s after its last message from it, its "
            "process ended %.3f s after the kill (link.timeout %.1f s, ramp 0.05 s)\n",
            victim, silent, stoppedAfter, kTimeout);
        EXPECT_EQ(m.at("status"), "interlock");
        EXPECT_EQ(m.at("interlock").at("limit"), "link.timeout");
        const TimeSeries ts = TimeSeries::readCsv(otherDir + "/timeseries.csv");
        EXPECT_EQ(long(ts.rows()), m.at("samples").get<long>());
        EXPECT_GT(ts.rows(), 500u);
        EXPECT_LT(long(ts.rows()), 3000L);
        if (std::string(victim) == "substructure") {
            // The table held its last target and ramped it to rest: the last row's reference is 0.
            const auto xr = ts.get("x_ref");
            EXPECT_EQ(xr.back(), 0.0);
            const long ramp = m.at("link").at("watchdog").at("ramp_samples").get<long>();
            EXPECT_EQ(ramp, 50);
            const size_t trip = xr.size() - 1 - size_t(ramp);
            for (size_t j = 0; j <= size_t(ramp); ++j)
                EXPECT_NEAR(xr[trip + j], xr[trip] * (1.0 - double(j) / double(ramp)),
                            1e-9 * std::abs(xr[trip]))
                    << j;  // timeseries.csv's 10 digits
        }
    }
}

TEST(Link, BadMessagesAreCountedAndDroppedAndTheRunGoesOn) {
    const std::string dir = tempPath("link_bad");
    fs::create_directories(dir);
    const Child serve = startDrcServe(" --link.timeout 5", dir + "/serve");
    TestSubstructure client(listeningPort(serve));
    // The table's session: the vbi defaults (3142 samples at 1 kHz).
    const std::string measurements = "t,x_table_meas,a_table_meas";
    const std::string hello =
        "role=substructure\nmode=lockstep\nrate_hz=1000\nsamples=3142\nmeasurements=" + measurements +
        "\ntargets=x_ref\n";
    // A wrong version at the handshake (version 1's, one table only) is
    // refused, with the reason; the table waits on.
    client.send(datagram(1, 1, client.nextSeq(), -1, {}, hello));
    std::optional<Received> r = client.receive();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->type, 3);
    EXPECT_NE(r->text.find("version 1, this side speaks 2"), std::string::npos) << r->text;
    // A session it cannot serve: refused with the reason.
    client.send(datagram(
        2, 1, client.nextSeq(), -1, {},
        "role=substructure\nmode=lockstep\nrate_hz=2000\nsamples=3142\nmeasurements=t\ntargets=x_ref\n"));
    r = client.receive();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->type, 3);
    EXPECT_NE(r->text.find("control.rate_hz 2000"), std::string::npos) << r->text;
    client.send(datagram(2, 1, client.nextSeq(), -1, {}, hello));
    r = client.receive();
    ASSERT_TRUE(r);
    ASSERT_EQ(r->type, 2) << r->text;
    EXPECT_NE(r->text.find("measurements=" + measurements), std::string::npos) << r->text;

    std::map<std::string, long> sent;  // what this client sent wrong, by the count it should land in
    long answered = 0;
    for (long k = 0; k < 3142; ++k) {
        r = client.receive();
        ASSERT_TRUE(r) << "no measurement for sample " << k;
        ASSERT_EQ(r->type, 4);
        ASSERT_EQ(r->sample, k);
        ASSERT_EQ(r->values.size(), 3u);
        EXPECT_EQ(r->values[0], 1e-3 * double(k));  // t
        if (k % 500 == 7) {
            std::vector<unsigned char> bad = datagram(2, 5, client.nextSeq(), k, {0.0});
            bad[0] = 'X';  // no magic
            client.send(bad);
            ++sent["malformed"];
            client.send(std::vector<unsigned char>(9000, 0x55));  // longer than any message
            ++sent["oversized"];
            client.send(datagram(7, 5, client.nextSeq(), k, {0.0}));  // another version
            ++sent["wrong_version"];
            client.send(datagram(2, 5, client.nextSeq(), k, {0.0, 1.0}));  // two values where one was agreed
            ++sent["malformed"];
            std::vector<unsigned char> cut = datagram(2, 5, client.nextSeq(), k, {0.0});
            cut.resize(cut.size() - 3);  // shorter than its count says
            client.send(cut);
            ++sent["malformed"];
            // Reordered: the next good one goes first, an older seq after it.
            const uint32_t older = client.nextSeq();
            client.send(datagram(2, 5, client.nextSeq(), k, {0.0}));
            client.send(datagram(2, 5, older, k, {0.0}));
            ++sent["out_of_order"];
        } else {
            client.send(datagram(2, 5, client.nextSeq(), k, {0.0}));
        }
        ++answered;
    }
    r = client.receive();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->type, 6);  // bye
    EXPECT_NE(r->text.find("status=ok"), std::string::npos) << r->text;
    ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
    const auto m = metricsOf(dir + "/serve");
    const auto& link = m.at("link");
    for (const auto& [count, n] : sent)
        EXPECT_EQ(link.at(count).get<long>(), n + (count == "wrong_version")) << count;
    EXPECT_EQ(link.at("targets_accepted").get<long>(), answered);
    // The table followed the targets it accepted (x_ref = 0) and recorded no bridge column it was not sent.
    const TimeSeries ts = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
    EXPECT_EQ(long(ts.rows()), answered);
    EXPECT_EQ(peakOf(ts.get("x_ref")), 0.0);
    EXPECT_EQ(ts.column("F_I"), -1);
    EXPECT_FALSE(m.contains("max_midspan_deflection_m"));
}

TEST(Link, AMismatchedSubstructureIsRefusedWithTheReasonAndNothingWritten) {
    const std::string dir = tempPath("link_refused");
    fs::create_directories(dir);
    const Child serve = startDrcServe("", dir + "/serve");
    const int port = listeningPort(serve);
    // Another run length (another speed) is another session.
    const Child link =
        start("vbi --link udp://127.0.0.1:" + std::to_string(port) +
                  " --engine reference --controller drc --run.speed_kmh 300 --out " + dir + "/sub",
              dir + "/link");
    EXPECT_EQ(finish(link), 1);
    std::string err = slurp(link.err);
    EXPECT_NE(err.find("refused the link:"), std::string::npos) << err;
    EXPECT_NE(err.find("samples asked"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(dir + "/sub"));
    // The table still waits; SIGTERM ends it with nothing written.
    ::kill(serve.pid, SIGTERM);
    EXPECT_EQ(finish(serve), 128 + SIGTERM);
    EXPECT_FALSE(fs::exists(dir + "/serve"));
    // No table at all: the substructure gives up after link.timeout.
    EXPECT_EQ(runVrths("vbi --link udp://127.0.0.1:" + std::to_string(port) + " --link.timeout 0.3 --out " +
                           dir + "/none",
                       &err),
              1);
    EXPECT_NE(err.find("no table answered"), std::string::npos) << err;
    // Bad endpoints are bad input.
    EXPECT_EQ(runVrths("vbi --link tcp://127.0.0.1:5 --out " + dir + "/x", &err), 2);
    EXPECT_NE(err.find("link"), std::string::npos) << err;
    EXPECT_EQ(runVrths("serve --listen udp://nowhere:5 --out " + dir + "/x", &err), 2);
    EXPECT_NE(err.find("listen"), std::string::npos) << err;
    EXPECT_EQ(runVrths("serve --out " + dir + "/x", &err), 2);
    EXPECT_FALSE(fs::exists(dir + "/x"));
}

TEST(LinkProtocol, EveryMessageReadsBackAndEveryDefectIsNamed) {
    LinkMessage m;
    m.type = MessageType::Target;
    m.seq = 41;
    m.sample = 1234567890123;
    m.timestamp = 12.5;
    m.values = {1.0, -2.5e-300, 3.0};
    const auto bytes = encodeMessage(m);
    ASSERT_EQ(bytes.size(), 32u + 24u);
    // The documented layout, byte by byte.
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "VRTL");
    EXPECT_EQ(getLe(bytes.data() + 4, 2), 2u);
    EXPECT_EQ(getLe(bytes.data() + 6, 2), 5u);
    EXPECT_EQ(getLe(bytes.data() + 8, 4), 41u);
    EXPECT_EQ(getLe(bytes.data() + 12, 4), 3u);
    EXPECT_EQ(int64_t(getLe(bytes.data() + 16, 8)), 1234567890123);
    EXPECT_EQ(getF64(bytes.data() + 24), 12.5);
    EXPECT_EQ(getF64(bytes.data() + 40), -2.5e-300);
    const DecodedMessage d = decodeMessage(bytes.data(), bytes.size());
    ASSERT_EQ(d.problem, MessageProblem::None) << d.detail;
    EXPECT_EQ(d.message.values, m.values);
    EXPECT_EQ(d.message.sample, m.sample);
    // The same bytes the test's own writer makes.
    EXPECT_EQ(datagram(2, 5, 41, 1234567890123, {1.0, -2.5e-300, 3.0}).size(), bytes.size());

    auto defect = [](std::vector<unsigned char> b, size_t length) {
        return decodeMessage(b.data(), length).problem;
    };
    EXPECT_EQ(defect(bytes, 31), MessageProblem::Malformed);
    EXPECT_EQ(defect(bytes, bytes.size() - 8), MessageProblem::Malformed);  // count 3, two values there
    auto noMagic = bytes;
    noMagic[3] = 'X';
    EXPECT_EQ(defect(noMagic, noMagic.size()), MessageProblem::Malformed);
    auto version = bytes;
    version[4] = 9;
    EXPECT_EQ(defect(version, version.size()), MessageProblem::WrongVersion);
    auto type = bytes;
    type[6] = 77;
    EXPECT_EQ(defect(type, type.size()), MessageProblem::Malformed);
    EXPECT_EQ(defect(bytes, kLinkMaxMessageBytes + 1), MessageProblem::Oversized);
    // Random bytes never throw and are never taken for a message unless they are one.
    std::mt19937 rng(3);
    for (int i = 0; i < 20000; ++i) {
        std::vector<unsigned char> b(size_t(rng() % 80));
        for (auto& c : b) c = static_cast<unsigned char>(rng());
        if (b.size() >= 4 && rng() % 2) std::memcpy(b.data(), "VRTL", 4);
        const DecodedMessage r = decodeMessage(b.data(), b.size());
        if (r.problem == MessageProblem::None) EXPECT_EQ(encodeMessage(r.message), b);
    }
    // The handshake's fields.
    std::map<std::string, std::string> f;
    std::string why;
    EXPECT_TRUE(parseFields("a=1\nb=x,y\n", f, why));
    EXPECT_EQ(f["b"], "x,y");
    EXPECT_FALSE(parseFields("a=1\na=2\n", f, why));
    EXPECT_FALSE(parseFields("novalue\n", f, why));
    LinkSession s;
    std::string role;
    EXPECT_TRUE(parseFields(
        "role=substructure\nmode=realtime\nrate_hz=1000\nsamples=5\nmeasurements=t\ntargets=x_ref,F_I\n", f,
        why));
    ASSERT_TRUE(LinkSession::read(f, s, role, why)) << why;
    EXPECT_EQ(s.mode, LinkMode::Realtime);
    EXPECT_EQ(s.targets, (std::vector<std::string>{"x_ref", "F_I"}));
    f["targets"] = "x_ref,x_ref";
    EXPECT_FALSE(LinkSession::read(f, s, role, why));
    EXPECT_NE(why.find("twice"), std::string::npos);
    f["targets"] = "x ref";
    EXPECT_FALSE(LinkSession::read(f, s, role, why));
}

namespace {

/// A table written here from docs/LINK.md: it welcomes the substructure's
/// hello with the same session and sends the measurements it is told to.
class TestTable : public TestPeer {
public:
    TestTable() {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
        ::bind(m_fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
        socklen_t n = sizeof a;
        ::getsockname(m_fd, reinterpret_cast<sockaddr*>(&a), &n);
        m_port = ntohs(a.sin_port);
    }
    int port() const { return m_port; }
    /// The next datagram within `timeout` s (the sender becomes the peer); its type, sample, values, text.
    std::optional<Received> receive(double timeout = 10) { return receiveWithin(timeout, true); }

private:
    int m_port = 0;
};

/// The value of `key=` in a hello's lines.
std::string fieldOf(const std::string& text, const std::string& key) {
    const size_t at = text.find(key + "=");
    if (at == std::string::npos) return "";
    const size_t from = at + key.size() + 1;
    return text.substr(from, text.find('\n', from) - from);
}

}  // namespace

// A table that sends a NaN or an absurd measurement (1e300 m/s^2) does not
// drive the bridge: the substructure stops (interlock link.bad_measurement,
// exit 3), keeps the rows before it, counts it and tells the table.
TEST(Link, ANonFiniteOrAbsurdMeasurementStopsTheSubstructureAsAnInterlock) {
    const std::string dir = tempPath("link_bad_measurement");
    fs::create_directories(dir);
    constexpr long kBadAt = 40;
    for (const double bad : {std::nan(""), 1e300}) {
        SCOPED_TRACE(bad);
        const std::string out = dir + (std::isnan(bad) ? "/nan" : "/huge");
        TestTable table;
        const Child link = start("vbi --link udp://127.0.0.1:" + std::to_string(table.port()) +
                                     " --engine reference --controller drc --link.timeout 5 --out " + out,
                                 out);
        std::optional<Received> r = table.receive();
        ASSERT_TRUE(r);
        ASSERT_EQ(r->type, 1) << r->text;  // hello
        std::string welcome = r->text;
        welcome.replace(welcome.find("role=substructure"), 17, "role=table");
        const std::vector<std::string> channels = splitNames(fieldOf(r->text, "measurements"));
        ASSERT_EQ(channels[0], "t");
        ASSERT_EQ(channels[2], "a_table_meas");
        table.send(datagram(2, 2, table.nextSeq(), -1, {}, welcome));
        for (long k = 0; k <= kBadAt; ++k) {
            std::vector<double> y(channels.size(), 0.0);
            y[0] = 1e-3 * double(k);
            if (k == kBadAt) y[2] = bad;
            table.send(datagram(2, 4, table.nextSeq(), k, y));
            r = table.receive();
            ASSERT_TRUE(r) << "no answer at sample " << k;
            if (k < kBadAt) {
                ASSERT_EQ(r->type, 5);  // its target
                ASSERT_EQ(r->sample, k);
            }
        }
        // The answer to the bad one: a bye with the reason.
        ASSERT_EQ(r->type, 6) << r->text;
        EXPECT_NE(r->text.find("status=interlock"), std::string::npos) << r->text;
        EXPECT_NE(r->text.find("link.bad_measurement"), std::string::npos) << r->text;
        EXPECT_EQ(finish(link), 3) << slurp(link.err);
        const std::string err = slurp(link.err);
        EXPECT_NE(err.find("link.bad_measurement: a_table_meas = "), std::string::npos) << err;
        const auto m = metricsOf(out);
        EXPECT_EQ(m.at("status"), "interlock");
        EXPECT_EQ(m.at("interlock").at("limit"), "link.bad_measurement");
        EXPECT_EQ(m.at("link").at("bad_measurements").get<long>(), 1);
        const TimeSeries ts = TimeSeries::readCsv(out + "/timeseries.csv");
        EXPECT_EQ(long(ts.rows()), kBadAt);  // the rows before it, each finite
        for (const auto& name : ts.columns())
            for (double v : ts.get(name)) EXPECT_TRUE(std::isfinite(v)) << name;
        EXPECT_TRUE(std::isfinite(m.at("max_F_I_N").get<double>()));
        EXPECT_LT(m.at("max_F_I_N").get<double>(), 1e7);
    }
}

// A datagram from the substructure's own address with seq 0xFFFFFFFF (a
// stale target), or one 2^30 ahead, changes nothing: every later message of
// the real substructure is still taken and the run ends ok. The
// substructure's own seq wraps around (from 0xFFFFFF00) on the way.
TEST(Link, AForgedSeqFromThePeerIsDroppedWithoutStateAndSeqsWrapAround) {
    const std::string dir = tempPath("link_forged_seq");
    fs::create_directories(dir);
    const Child serve = startDrcServe(" --link.timeout 2", dir + "/serve");
    TestSubstructure client(listeningPort(serve));
    uint32_t seq = 0xFFFFFF00u;
    client.send(datagram(2, 1, seq++, -1, {},
                         "role=substructure\nmode=lockstep\nrate_hz=1000\nsamples=3142\nmeasurements=t\n"
                         "targets=x_ref\n"));
    std::optional<Received> r = client.receive();
    ASSERT_TRUE(r);
    ASSERT_EQ(r->type, 2) << r->text;
    for (long k = 0; k < 3142; ++k) {
        r = client.receive();
        ASSERT_TRUE(r) << "no measurement for sample " << k;
        ASSERT_EQ(r->type, 4) << r->text;
        ASSERT_EQ(r->sample, k);
        client.send(datagram(2, 5, seq++, k, {0.0}));
        // Each arrives while the table waits for sample k + 1. Before the
        // wrap 0xFFFFFFFF is newer (a stale target, dropped); after it,
        // behind (out of order); 2^30 ahead is newer (stale).
        if (k == 100 || k == 1000) client.send(datagram(2, 5, 0xFFFFFFFFu, k, {0.0}));
        if (k == 2000) client.send(datagram(2, 5, seq + 0x40000000u, k, {0.0}));
    }
    r = client.receive();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->type, 6);
    EXPECT_NE(r->text.find("status=ok"), std::string::npos) << r->text;
    ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
    const auto m = metricsOf(dir + "/serve");
    const auto& link = m.at("link");
    EXPECT_EQ(link.at("targets_accepted").get<long>(), 3142);
    EXPECT_EQ(link.at("out_of_order").get<long>(), 1);
    EXPECT_EQ(link.at("stale").get<long>(), 2);
    EXPECT_EQ(link.at("resent").get<long>(), 0);
}

// The same at the table: a target with a non-finite value (here a signal of
// the substructure's) or an x_ref of 1e300 m is refused, the last good
// target ramped to rest (interlock link.bad_measurement, exit 3, rows kept).
TEST(Link, ANonFiniteOrAbsurdTargetStopsTheTableAsAnInterlock) {
    const std::string dir = tempPath("link_bad_target");
    fs::create_directories(dir);
    constexpr long kBadAt = 50;
    for (const auto& [bad, name] : std::vector<std::pair<std::vector<double>, std::string>>{
             {{1e-3, std::nan("")}, "nan"}, {{1e300, 0.0}, "huge"}}) {
        SCOPED_TRACE(name);
        const std::string out = dir + "/" + name;
        const Child serve = startDrcServe(" --link.timeout 5", out);
        TestSubstructure client(listeningPort(serve));
        client.send(datagram(2, 1, client.nextSeq(), -1, {},
                             "role=substructure\nmode=lockstep\nrate_hz=1000\nsamples=3142\nmeasurements=t\n"
                             "targets=x_ref,F_I\n"));
        std::optional<Received> r = client.receive();
        ASSERT_TRUE(r);
        ASSERT_EQ(r->type, 2) << r->text;
        for (long k = 0;; ++k) {
            r = client.receive();
            ASSERT_TRUE(r) << "nothing at sample " << k;
            if (r->type == 6) break;  // bye
            ASSERT_LE(k, kBadAt) << "the table went on past the bad target";
            ASSERT_EQ(r->type, 4);
            client.send(
                datagram(2, 5, client.nextSeq(), k, k == kBadAt ? bad : std::vector<double>{1e-3, 1.0}));
        }
        EXPECT_NE(r->text.find("status=interlock"), std::string::npos) << r->text;
        EXPECT_EQ(finish(serve), 3) << slurp(serve.err);
        const auto m = metricsOf(out);
        EXPECT_EQ(m.at("interlock").at("limit"), "link.bad_measurement");
        EXPECT_EQ(m.at("link").at("bad_measurements").get<long>(), 1);
        const TimeSeries ts = TimeSeries::readCsv(out + "/timeseries.csv");
        EXPECT_GT(long(ts.rows()), kBadAt);  // the rows, and the ramp's
        for (const char* column : {"x_ref", "F_I"})
            for (double v : ts.get(column)) EXPECT_TRUE(std::isfinite(v) && std::fabs(v) <= 1.0) << column;
        EXPECT_EQ(ts.get("x_ref").back(), 0.0);  // ramped to rest
    }
}

// The link carries the car's tables: the split car run on 1, 2 and 4
// tables (each table's measurements one way, each table's reference and the
// bridge's signals the other) is the in-process run bit for bit, and the
// substructure's directory holds the bridge's columns of that run; so is a
// preview controller's.
TEST(Link, TheCarOnOneTwoAndFourTablesSplitOverTheLinkEqualsTheInProcessRunBitForBit) {
    struct Split {
        int tables;
        std::string options;
    };
    // The last: a preview controller over a rough track, whose known part
    // of each table's reference (the track ahead) the table takes from its
    // own copy of the bridge substructure, as in process.
    for (const auto& [tables, options] :
         std::vector<Split>{{1, "--engine reference --controller drc"},
                            {2, "--engine simbody --controller drc"},
                            {4, "--engine reference --controller drc"},
                            {4, "--engine reference --controller drc-preview --irregularity german-high"}}) {
        SCOPED_TRACE(std::to_string(tables) + " tables, " + options);
        const std::string dir = tempPath("link_car_" + std::to_string(tables));
        fs::remove_all(dir);
        fs::create_directories(dir);
        // A generous watchdog: the table lays its track before sample 0 on a loaded machine.
        const std::string args =
            " --specimen car --tables " + std::to_string(tables) + " " + options + " --link.timeout 5";
        const auto [serve, link] = startSplit(dir, args);
        ASSERT_EQ(finish(link), 0) << slurp(link.err);
        ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
        std::string err;
        ASSERT_EQ(runVrths("vbi" + args + " --out " + dir + "/inproc", &err), 0) << err;

        expectServedIsInProcess(dir);
        const auto served = metricsOf(dir + "/serve"), inproc = metricsOf(dir + "/inproc");
        const auto& link_ = served.at("link");
        EXPECT_EQ(link_.at("specimen"), "car");
        EXPECT_EQ(link_.at("tables").get<int>(), tables);
        EXPECT_EQ(link_.at("targets_accepted").get<long>(), inproc.at("samples").get<long>());
        // Every table's references and measurements crossed.
        const TimeSeries in = TimeSeries::readCsv(dir + "/inproc/timeseries.csv");
        const TimeSeries sub = TimeSeries::readCsv(dir + "/substructure/timeseries.csv");
        ASSERT_EQ(sub.rows(), in.rows());
        for (int j = 1; j <= tables; ++j)
            for (const std::string q : {"x_ref_", "x_table_meas_", "F_actuator_meas_", "a_table_meas_"})
                EXPECT_GE(sub.column(q + std::to_string(j)), 0) << q << j;
        for (const char* col : {"F_I_1", "F_I_4", "midspan_1"}) EXPECT_GE(sub.column(col), 0) << col;
        for (const auto& col : sub.columns()) {
            ASSERT_GE(in.column(col), 0) << col << " is no column of the in-process run";
            EXPECT_EQ(sub.get(col), in.get(col)) << col;
        }
        const auto bridge = metricsOf(dir + "/substructure");
        EXPECT_EQ(bridge.at("status"), "ok");
        EXPECT_EQ(bridge.at("max_F_I_N"), inproc.at("max_F_I_N"));
        fs::remove_all(dir);
    }
}

// link.mode = realtime and the watchdog as for one table: the car on four
// tables in realtime completes (every sample had its targets or held the
// last ones); its substructure killed mid-run, the table's watchdog ramps
// every table's last target to rest and stops (exit 3, rows kept).
TEST(Link, TheCarOnFourTablesRunsInRealtimeAndItsWatchdogRampsEveryTableToRest) {
    const std::string args =
        " --specimen car --tables 4 --engine reference --controller drc --link.mode realtime";
    for (const bool kill : {false, true}) {
        SCOPED_TRACE(kill ? "substructure killed" : "to the end");
        const std::string dir = tempPath(kill ? "link_car_kill" : "link_car_realtime");
        fs::remove_all(dir);
        fs::create_directories(dir);
        // A generous watchdog for the whole run (a busy machine may hold targets); 0.5 s for the kill.
        const std::string timeout = kill ? " --link.timeout 0.5" : " --link.timeout 2";
        const Child serve = start(
            "serve --listen udp://127.0.0.1:0" + args + timeout + " --out " + dir + "/serve", dir + "/serve");
        const int port = listeningPort(serve);
        const Child link = start("vbi --link udp://127.0.0.1:" + std::to_string(port) + args + timeout +
                                     " --out " + dir + "/substructure",
                                 dir + "/link");
        if (kill) {
            // Mid-run: the paced run lasts 3.3 s of wall time.
            std::this_thread::sleep_for(std::chrono::milliseconds(1000));
            ASSERT_EQ(::kill(link.pid, SIGKILL), 0);
            EXPECT_EQ(finish(link), 128 + SIGKILL);
            EXPECT_EQ(finish(serve, 30), 3) << slurp(serve.err);
        } else {
            ASSERT_EQ(finish(link), 0) << slurp(link.err);
            ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
        }
        const auto m = metricsOf(dir + "/serve");
        const auto& l = m.at("link");
        EXPECT_EQ(l.at("mode"), "realtime");
        EXPECT_EQ(l.at("tables").get<int>(), 4);
        const TimeSeries ts = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
        EXPECT_EQ(long(ts.rows()), m.at("samples").get<long>());
        if (!kill) {
            EXPECT_EQ(m.at("status"), "ok");
            EXPECT_EQ(l.at("targets_accepted").get<long>() + l.at("held").get<long>(), long(ts.rows()));
            continue;
        }
        EXPECT_EQ(m.at("interlock").at("limit"), "link.timeout");
        const long ramp = l.at("watchdog").at("ramp_samples").get<long>();
        ASSERT_EQ(ramp, 50);
        ASSERT_GT(long(ts.rows()), ramp + 100);
        const size_t trip = ts.rows() - 1 - size_t(ramp);
        int moving = 0;
        for (int j = 1; j <= 4; ++j) {
            const auto xr = ts.get("x_ref_" + std::to_string(j));
            EXPECT_EQ(xr.back(), 0.0) << j;  // at rest
            moving += xr[trip] != 0.0;
            for (long i = 0; i <= ramp; ++i)
                EXPECT_NEAR(xr[trip + size_t(i)], xr[trip] * (1.0 - double(i) / double(ramp)),
                            1e-9 * std::abs(xr[trip]))
                    << "table " << j << ", ramp sample " << i;  // timeseries.csv's 10 digits
        }
        EXPECT_EQ(moving, 4);  // every table had a target of its own to ramp down
        fs::remove_all(dir);
    }
}

// The handshake compares what stands on the tables: sides that differ in
// specimen or in tables both stop before sample 0 (exit 2, one line naming
// both sides' values, nothing written on either side).
TEST(Link, ASplitRunWhoseSidesDifferInSpecimenOrTablesIsRefusedOnBothSidesBeforeSample0) {
    struct Mismatch {
        std::string table, substructure, key, tableSays, substructureSays;
    };
    for (const Mismatch& m : std::vector<Mismatch>{{"--specimen car --tables 4", "--specimen car --tables 2",
                                                    "'4' for tables", "car on 4 tables", "car on 2 tables"},
                                                   {"", "--specimen car --tables 1", "'quarter' for specimen",
                                                    "quarter on 1 table", "car on 1 table"},
                                                   {"--specimen car --tables 1", "", "'car' for specimen",
                                                    "car on 1 table", "quarter on 1 table"}}) {
        SCOPED_TRACE(m.table + " | " + m.substructure);
        const std::string dir = tempPath("link_mismatch");
        fs::remove_all(dir);
        fs::create_directories(dir);
        const std::string common = " --engine reference --controller drc --link.timeout 5";
        const Child serve =
            start("serve --listen udp://127.0.0.1:0 " + m.table + common + " --out " + dir + "/serve",
                  dir + "/serve");
        const int port = listeningPort(serve);
        const Child link = start("vbi --link udp://127.0.0.1:" + std::to_string(port) + " " + m.substructure +
                                     common + " --out " + dir + "/substructure",
                                 dir + "/link");
        EXPECT_EQ(finish(link, 60), 2);
        EXPECT_EQ(finish(serve, 60), 2);
        for (const Child* side : {&serve, &link}) {
            const std::string err = slurp(side->err);
            EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
            EXPECT_NE(err.find(m.tableSays), std::string::npos) << err;
            EXPECT_NE(err.find(m.substructureSays), std::string::npos) << err;
        }
        EXPECT_NE(slurp(serve.err).find(m.key), std::string::npos) << slurp(serve.err);
        EXPECT_FALSE(fs::exists(dir + "/serve"));
        EXPECT_FALSE(fs::exists(dir + "/substructure"));
        fs::remove_all(dir);
    }
}

// What a link cannot serve is bad input before a socket is opened or a file
// written: the car's table side needs a table controller (a standard model
// has none) as the quarter vehicle's does.
TEST(Link, TheCarsTableWithoutATableControllerIsRefusedBeforeListening) {
    const std::string dir = tempPath("link_car_standard");
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const std::string specimen : {"", " --specimen car --tables 4"}) {
        SCOPED_TRACE(specimen);
        const Child c = start("serve --listen udp://127.0.0.1:0 --engine reference --controller standard" +
                                  specimen + " --out " + dir + "/out",
                              dir + "/serve");
        EXPECT_EQ(finish(c, 60), 2);
        const std::string err = slurp(c.err);
        EXPECT_NE(err.find("'standard' for controller"), std::string::npos) << err;
        EXPECT_NE(err.find("not a standard model"), std::string::npos) << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_EQ(slurp(c.out).find("listening"), std::string::npos);
        EXPECT_FALSE(fs::exists(dir + "/out"));
    }
    fs::remove_all(dir);
}

TEST(LinkInbox, SeqsCompareWithWrapAroundAndADroppedMessageChangesNoState) {
    EXPECT_TRUE(seqNewer(0, 0xFFFFFFFFu));
    EXPECT_TRUE(seqNewer(5, 0xFFFFFFF0u));
    EXPECT_FALSE(seqNewer(0xFFFFFFFFu, 100));
    EXPECT_FALSE(seqNewer(7, 7));
    EXPECT_TRUE(seqNewer(0x7FFFFFFFu, 0));
    EXPECT_FALSE(seqNewer(0x80000000u, 0));  // half the space ahead reads as behind

    sockaddr_in table{}, other{};
    table.sin_family = other.sin_family = AF_INET;
    table.sin_port = htons(4000);
    other.sin_port = htons(4001);
    table.sin_addr.s_addr = other.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    LinkSession session;
    session.rateHz = 1000;
    session.samples = 10;
    session.measurements = {"t", "a_table_meas"};
    session.targets = {"x_ref"};
    LinkInbox inbox;
    inbox.setPeer(table, 0xFFFFFFFEu, 0.0);
    const auto offer = [&](uint32_t seq, long k, std::vector<double> y, const sockaddr_in& from,
                           long expected, long answered, double now) {
        const std::vector<unsigned char> b = datagram(2, 4, seq, k, y);
        std::optional<ReceivedDatagram> d = inbox.screen(b.data(), b.size(), from);
        if (!d) return std::string("skipped");
        return std::to_string(
            int(judgeAtSubstructure(inbox, session, d->message, expected, answered, now).action));
    };
    using A = SubstructureVerdict::Action;
    EXPECT_EQ(offer(0xFFFFFFFFu, 0, {0.0, 1.0}, table, 0, -1, 1.0), std::to_string(int(A::Measurement)));
    EXPECT_EQ(*inbox.lastSeq(), 0xFFFFFFFFu);
    EXPECT_EQ(inbox.lastGoodAt(), 1.0);
    // Past the wrap: seq 0 is newer.
    EXPECT_EQ(offer(0, 1, {1e-3, 1.0}, table, 1, 0, 2.0), std::to_string(int(A::Measurement)));
    EXPECT_EQ(*inbox.lastSeq(), 0u);
    // Dropped, whatever their seq: nothing moves.
    EXPECT_EQ(offer(0x40000000u, 0, {0.0, 1.0}, table, 2, 1, 3.0), std::to_string(int(A::Drop)));   // stale
    EXPECT_EQ(offer(0x40000001u, 5, {5e-3, 1.0}, table, 2, 1, 3.0), std::to_string(int(A::Drop)));  // ahead
    EXPECT_EQ(offer(0x40000002u, 2, {2e-3}, table, 2, 1, 3.0), std::to_string(int(A::Drop)));  // one value
    EXPECT_EQ(offer(0x40000003u, 2, {2e-3, 1.0}, other, 2, 1, 3.0), "skipped");                // foreign
    EXPECT_EQ(offer(0xFFFFFFFFu, 2, {2e-3, 1.0}, table, 2, 1, 3.0), "skipped");                // behind
    EXPECT_EQ(offer(0x40000004u, 2, {2e-3, NAN}, table, 2, 1, 3.0), std::to_string(int(A::Bad)));
    EXPECT_EQ(offer(0x40000005u, 2, {2e-3, 2e4}, table, 2, 1, 3.0), std::to_string(int(A::Bad)));
    EXPECT_EQ(offer(0x40000006u, 2, {0.5, 1.0}, table, 2, 1, 3.0), std::to_string(int(A::Bad)));  // t
    EXPECT_EQ(*inbox.lastSeq(), 0u);
    EXPECT_EQ(inbox.lastGoodAt(), 2.0);
    const LinkCounts& c = inbox.counts();
    EXPECT_EQ(c.received, 10);
    EXPECT_EQ(c.stale, 1);
    EXPECT_EQ(c.outOfOrder, 2);
    EXPECT_EQ(c.malformed, 1);
    EXPECT_EQ(c.foreign, 1);
    EXPECT_EQ(c.badMeasurements, 3);
    // Still the run goes on: the measurement of sample 2 is taken.
    EXPECT_EQ(offer(1, 2, {2e-3, 1.0}, table, 2, 1, 4.0), std::to_string(int(A::Measurement)));
}
