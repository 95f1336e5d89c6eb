// vrths as an OpenFresco server (`vrths serve --protocol openfresco`,
// docs/LINK.md "OpenFresco"), driven by clients written here from the
// protocol's description (the element variant of OpenSees's GenericClient
// and OpenFresco's C client, over TCP and UDP; the site variant of a remote
// ExperimentalSite): a 1000-step trial gets the table response of an
// in-process run driven by the same targets — the same rows, and forces
// equal to the interface force recomputed here from that run's measured
// load cell and platen acceleration (F_s - m_t a); the oil-column stiffness of
// the identified Eq. 5 table; sizes and commands it does not serve are
// refused with the reason. Every client is bounded (its steps, a poll
// timeout) and every process killed after a generous limit.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "SafetySupport.h"
#include "ServeSupport.h"
#include "TestSupport.h"
#include "apps/cli/Process.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Run.h"
#include "models/Json.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

constexpr long kSteps = 1000;
constexpr const char* kTable = " --controller drc --engine reference --chirp.duration 1.5";

/// The trial: a 2 mm, 2 Hz sine (t_k = k ms).
double trial(long k) { return 0.002 * std::sin(2 * M_PI * 2.0 * 1e-3 * double(k)); }

/// A client's end of the connection: whole messages over TCP, or datagrams
/// of at most `piece` bytes over UDP (OpenFresco's C client: 512).
class Connection {
public:
    Connection(const std::string& scheme, int port, size_t piece = 65536)
        : m_udp(scheme == "udp"), m_piece(piece) {
        m_fd = ::socket(AF_INET, m_udp ? SOCK_DGRAM : SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(uint16_t(port));
        ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
        if (::connect(m_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
            throw std::runtime_error("connect");
        const int on = 1;
        if (!m_udp) ::setsockopt(m_fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    }
    ~Connection() { ::close(m_fd); }
    void send(const std::vector<unsigned char>& b) {
        for (size_t at = 0; at < b.size(); at += m_udp ? m_piece : b.size())
            if (::send(m_fd, b.data() + at, std::min(b.size() - at, m_udp ? m_piece : b.size()),
                       MSG_NOSIGNAL) < 0)
                throw std::runtime_error("send");
    }
    /// n bytes (UDP: as many datagrams as it takes), within 10 s.
    std::vector<unsigned char> receive(size_t n) {
        std::vector<unsigned char> b;
        while (b.size() < n) {
            pollfd p{m_fd, POLLIN, 0};
            if (::poll(&p, 1, 10000) <= 0) throw std::runtime_error("no answer");
            unsigned char buf[65536];
            const ssize_t got = ::recv(m_fd, buf, sizeof buf, 0);
            if (got <= 0) throw std::runtime_error("closed");
            b.insert(b.end(), buf, buf + got);
        }
        return b;
    }

private:
    int m_fd = -1;
    bool m_udp;
    size_t m_piece;
};

std::vector<unsigned char> int32s(const std::vector<int>& v) {
    std::vector<unsigned char> b;
    for (int x : v)
        for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>((uint32_t(x) >> (8 * i)) & 0xff));
    return b;
}
std::vector<unsigned char> doubles(const std::vector<double>& v) {
    std::vector<unsigned char> b;
    for (double d : v) {
        uint64_t u;
        std::memcpy(&u, &d, 8);
        for (int i = 0; i < 8; ++i) b.push_back(static_cast<unsigned char>((u >> (8 * i)) & 0xff));
    }
    return b;
}
std::vector<double> toDoubles(const std::vector<unsigned char>& b) {
    std::vector<double> v(b.size() / 8);
    for (size_t i = 0; i < v.size(); ++i) {
        uint64_t u = 0;
        for (int j = 7; j >= 0; --j) u = (u << 8) | b[8 * i + size_t(j)];
        std::memcpy(&v[i], &u, 8);
    }
    return v;
}

/// The element variant's client, as GenericClient (time = 1) or the C client (time = 0) writes it.
struct ElementClient {
    Connection& c;
    int dataSize;
    bool withTime;
    std::vector<double> buf = std::vector<double>(size_t(dataSize), 0.0);

    void header() { c.send(int32s({1, 1, 1, 0, withTime ? 1 : 0, 0, 0, 0, 1, 0, dataSize})); }
    void command(int code) {
        buf[0] = code;
        c.send(doubles(buf));
    }
    std::vector<double> ask(int code) {
        command(code);
        return toDoubles(c.receive(size_t(dataSize) * 8));
    }
    /// Step k: the trial (3), its force (10), the commit (5); returns the force.
    double step(long k) {
        buf[1] = trial(k);
        buf[2] = 0.0;  // velocity and acceleration: carried, not used by a displacement-controlled table
        buf[3] = 0.0;
        if (withTime) buf[4] = 1e-3 * double(k);
        command(3);
        const double f = ask(10)[0];
        command(5);
        return f;
    }
};

/// The in-process run the trial must reproduce: the same table, the trial as its reference.
class Trial : public ReferenceSource {
public:
    double reference(long k, double, const Measurement&) override { return trial(std::min(k, kSteps - 1)); }
};

struct InProcess {
    TimeSeries series;
    std::vector<double> force;  // the interface force F_s - m_t a at each sample, recomputed here
};

const InProcess& inProcess() {
    static const InProcess run = [] {
        const Config cfg = referenceChirpConfig("drc", "1.5");
        Trial reference;
        RunHooks hooks;
        hooks.reference = &reference;
        InProcess r;
        r.series = Case::chirp(cfg).run({}, {}, hooks).series();
        // The interface force: the load cell less the platen's inertia, both as measured.
        const double mt = PlantParams::fromConfig(cfg).table.platenMass;
        const auto at = r.series.get("a_table_meas"), fs = r.series.get("F_actuator_meas");
        for (size_t k = 0; k < at.size(); ++k) {
            const double f = fs[k] - mt * at[k];
            r.force.push_back(f);
        }
        return r;
    }();
    return run;
}

/// The force of step k is the table's response one sample later.
void expectForces(const std::vector<double>& got) {
    const InProcess& in = inProcess();
    ASSERT_LE(got.size() + 1, in.force.size());
    for (size_t k = 0; k < got.size(); ++k) ASSERT_EQ(got[k], in.force[k + 1]) << "step " << k;
}

}  // namespace

TEST(OpenFresco, AThousandStepTrialGetsTheTableResponseOfTheInProcessRun) {
    const std::string dir = tempPath("openfresco_tcp");
    fs::create_directories(dir);
    const Child serve = start("serve --protocol openfresco --listen tcp://127.0.0.1:0" + std::string(kTable) +
                                  " --out " + dir + "/serve",
                              dir + "/serve");
    const int port = listeningPort(serve, "tcp");
    std::vector<double> forces;
    double tangent = NAN, initial = NAN, damp = NAN, mass = NAN;
    {
        Connection c("tcp", port);
        ElementClient client{c, 256, true};
        client.header();
        initial = client.ask(12)[0];
        mass = client.ask(15)[0];
        for (long k = 0; k < kSteps; ++k) {
            forces.push_back(client.step(k));
            if (k == 10) {
                tangent = client.ask(13)[0];
                damp = client.ask(14)[0];
            }
        }
        client.command(99);
    }
    ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
    expectForces(forces);
    // The oil-column stiffness of the identified Eq. 5 table: -a32 m_t = 5.0257e4 s^-2 x 578.57 kg.
    EXPECT_NEAR(tangent, 5.0257e4 * 578.57, 1e-4 * 5.0257e4 * 578.57);
    EXPECT_EQ(initial, tangent);
    EXPECT_EQ(damp, 0.0);
    EXPECT_EQ(mass, 0.0);
    // The table's rows are the in-process run's, up to the DIE.
    const TimeSeries served = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
    const TimeSeries& in = inProcess().series;
    ASSERT_EQ(long(served.rows()), kSteps + 1);  // the DIE arrives while sample 1000 waits
    const std::string inCsv = dir + "/inproc.csv";
    in.writeCsv(inCsv);
    const TimeSeries inText = TimeSeries::readCsv(inCsv);  // both through the same 10-digit text
    for (const auto& col : inText.columns()) {
        const auto a = served.get(col), b = inText.get(col);
        for (long k = 0; k < kSteps; ++k) ASSERT_EQ(a[size_t(k)], b[size_t(k)]) << col << " row " << k;
    }
    // The recorded interface force of row k is what a request at sample k got.
    const auto fI = served.get("F_interface");
    for (long k = 0; k + 1 < kSteps; ++k)
        EXPECT_NEAR(fI[size_t(k + 1)], forces[size_t(k)], 1e-9 * (1 + std::abs(forces[k])));
    const auto m = parseJson(slurp(dir + "/serve/metrics.json"));
    EXPECT_EQ(m.at("status"), "ok");
    EXPECT_EQ(m.at("reference"), "openfresco");
    EXPECT_EQ(m.at("ended").at("by"), "openfresco.die");
    const auto& commands = m.at("openfresco").at("commands");
    EXPECT_EQ(commands.at("3 setTrialResponse").get<long>(), kSteps);
    EXPECT_EQ(commands.at("10 getForce").get<long>(), kSteps);
    EXPECT_EQ(commands.at("5 commitState").get<long>(), kSteps);
}

TEST(OpenFresco, TheCClientOverUdpAndARemoteSiteGetTheSameResponse) {
    constexpr long kShort = 200;
    // OpenFresco's C client over UDP: no time in the trial, 512-byte datagrams both ways.
    // OpenSees's GenericClient over UDP: the 1-byte handshake first, whole messages.
    for (const bool handshake : {false, true}) {
        SCOPED_TRACE(handshake ? "GenericClient over UDP" : "C client over UDP");
        const std::string dir = tempPath(std::string("openfresco_udp") + (handshake ? "_hs" : ""));
        fs::create_directories(dir);
        const Child serve = start("serve --protocol openfresco --listen udp://127.0.0.1:0" +
                                      std::string(kTable) + " --out " + dir + "/serve",
                                  dir + "/serve");
        const int port = listeningPort(serve, "udp");
        std::vector<double> forces;
        {
            Connection c("udp", port, handshake ? 65536 : 512);
            if (handshake) {
                c.send({'a'});
                EXPECT_EQ(c.receive(1), std::vector<unsigned char>{'b'});
            }
            ElementClient client{c, 256, handshake};
            client.header();
            for (long k = 0; k < kShort; ++k) forces.push_back(client.step(k));
            client.command(99);
        }
        ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
        expectForces(forces);
    }
    // The site variant over TCP: the endianness word, open, setup, then trial / daq / commit, DIE.
    const std::string dir = tempPath("openfresco_site");
    fs::create_directories(dir);
    const Child serve = start(
        "serve --protocol openfresco --openfresco.variant site --openfresco.tag 7 --listen "
        "tcp://127.0.0.1:0" +
            std::string(kTable) + " --out " + dir + "/serve",
        dir + "/serve");
    const int port = listeningPort(serve, "tcp");
    std::vector<double> forces, disps;
    {
        Connection c("tcp", port);
        c.send(int32s({1}));
        EXPECT_EQ(c.receive(4), int32s({1}));
        std::vector<double> open(256, 0.0);
        open[0] = 1;
        open[1] = 3;    // the shadow site's tag
        open[2] = 2.8;  // its OpenFresco version, echoed so that its check passes
        c.send(doubles(open));
        const auto opened = toDoubles(c.receive(256 * 8));
        EXPECT_EQ(opened[0], 0.0);
        EXPECT_EQ(opened[1], 7.0);
        EXPECT_EQ(opened[2], 2.8);
        std::vector<double> setup(256, 0.0);
        setup[0] = 2;
        setup[1] = 16;  // dataSize
        c.send(doubles(setup));
        c.send(int32s({1, 1, 1, 0, 1}));  // trial: disp, vel, accel, time
        c.send(int32s({1, 1, 1, 1, 1}));  // output: disp, vel, accel, force, time
        std::vector<double> msg(16, 0.0);
        for (long k = 0; k < kShort; ++k) {
            msg[0] = 3;
            msg[1] = trial(k);
            msg[4] = 1e-3 * double(k);
            c.send(doubles(msg));
            msg[0] = 6;
            c.send(doubles(msg));
            const auto daq = toDoubles(c.receive(16 * 8));
            disps.push_back(daq[0]);
            forces.push_back(daq[3]);
            EXPECT_EQ(daq[4], 1e-3 * double(k + 1));  // the answer's time: one sample after the trial
            msg[0] = 5;
            c.send(doubles(msg));
        }
        msg[0] = 99;
        c.send(doubles(msg));
        const auto bye = toDoubles(c.receive(16 * 8));
        EXPECT_EQ(bye[0], 4.0);
        EXPECT_EQ(bye[1], 7.0);
    }
    ASSERT_EQ(finish(serve), 0) << slurp(serve.err);
    expectForces(forces);
    const auto x = inProcess().series.get("x_table_meas");
    for (long k = 0; k < kShort; ++k) ASSERT_EQ(disps[size_t(k)], x[size_t(k + 1)]) << k;
}

TEST(OpenFresco, WhatIsNotServedIsRefusedWithTheReason) {
    const std::string dir = tempPath("openfresco_refused");
    fs::create_directories(dir);
    // Sizes: force control, two degrees of freedom, a dataSize too small for its own trial.
    for (const auto& [sizes, why] : std::vector<std::pair<std::vector<int>, std::string>>{
             {{1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 256}, "force control"},
             {{2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 256}, "one displacement"},
             {{1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 4}, "dataSize 4"}}) {
        SCOPED_TRACE(why);
        const std::string base = dir + "/refused_" + std::to_string(sizes[3]) + std::to_string(sizes[0]) +
                                 std::to_string(sizes[10]);
        const Child serve = start("serve --protocol openfresco --listen tcp://127.0.0.1:0" +
                                      std::string(kTable) + " --out " + dir + "/serve",
                                  base);
        const int port = listeningPort(serve, "tcp");
        {
            Connection c("tcp", port);
            c.send(int32s(sizes));
            EXPECT_THROW(c.receive(8), std::runtime_error);  // closed, no answer
        }
        EXPECT_EQ(finish(serve), 1);
        const std::string err = slurp(serve.err);
        EXPECT_NE(err.find("openfresco: the client's sizes are refused: "), std::string::npos) << err;
        EXPECT_NE(err.find(why), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(dir + "/serve"));
    }
    // A command it does not serve, mid-trial: the table ramps to rest and stops (exit 3, rows kept).
    const Child serve = start("serve --protocol openfresco --listen tcp://127.0.0.1:0" + std::string(kTable) +
                                  " --out " + dir + "/serve",
                              dir + "/serve");
    const int port = listeningPort(serve, "tcp");
    {
        Connection c("tcp", port);
        ElementClient client{c, 256, true};
        client.header();
        for (long k = 0; k < 50; ++k) client.step(k);
        client.command(4);  // execute: nothing a server does
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    EXPECT_EQ(finish(serve), 3);
    const auto m = parseJson(slurp(dir + "/serve/metrics.json"));
    EXPECT_EQ(m.at("interlock").at("limit"), "openfresco.unsupported");
    EXPECT_NE(m.at("interlock").at("message").get<std::string>().find("command 4 (execute)"),
              std::string::npos);
    const TimeSeries ts = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
    EXPECT_EQ(ts.get("x_ref").back(), 0.0);  // ramped to rest
    // A realtime link mode makes no sense for a client without the table's clock; a bad URL is bad input.
    std::string err;
    EXPECT_EQ(runVrths("serve --protocol openfresco --link.mode realtime --listen tcp://127.0.0.1:0 --out " +
                           dir + "/x",
                       &err),
              2);
    EXPECT_NE(err.find("link.mode"), std::string::npos) << err;
    EXPECT_EQ(runVrths("serve --protocol openfresco --listen http://127.0.0.1:0 --out " + dir + "/x", &err),
              2);
    EXPECT_NE(err.find("listen"), std::string::npos) << err;
    EXPECT_EQ(runVrths("serve --protocol opensees --listen tcp://127.0.0.1:0 --out " + dir + "/x", &err), 2);
    EXPECT_FALSE(fs::exists(dir + "/x"));
}

// A trial no table can follow (not finite, or beyond the link's 10 m bound)
// is a bad number from the network: the table ramps its last good target to
// rest and stops (interlock link.bad_measurement, exit 3, rows kept).
TEST(OpenFresco, ANonFiniteOrAbsurdTrialStopsTheTableAsABadMeasurement) {
    const std::string dir = tempPath("openfresco_bad_trial");
    fs::create_directories(dir);
    for (const double bad : {std::nan(""), 1e300}) {
        SCOPED_TRACE(bad);
        const std::string out = dir + (std::isnan(bad) ? "/nan" : "/huge");
        const Child serve = start(
            "serve --protocol openfresco --listen tcp://127.0.0.1:0" + std::string(kTable) + " --out " + out,
            out);
        const int port = listeningPort(serve, "tcp");
        {
            Connection c("tcp", port);
            ElementClient client{c, 256, true};
            client.header();
            for (long k = 0; k < 30; ++k) client.step(k);
            client.buf[1] = bad;
            client.command(3);
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        EXPECT_EQ(finish(serve), 3) << slurp(serve.err);
        const auto m = parseJson(slurp(out + "/metrics.json"));
        EXPECT_EQ(m.at("interlock").at("limit"), "link.bad_measurement");
        EXPECT_NE(m.at("interlock").at("message").get<std::string>().find("trial displacement"),
                  std::string::npos);
        const TimeSeries ts = TimeSeries::readCsv(out + "/timeseries.csv");
        EXPECT_GE(ts.rows(), 30u);
        for (double x : ts.get("x_ref")) EXPECT_TRUE(std::isfinite(x) && std::fabs(x) <= 0.002);
        EXPECT_EQ(ts.get("x_ref").back(), 0.0);  // ramped to rest
    }
}

// A client that closes the connection within its header is said to have
// closed it (not to have sent nothing within link.timeout); nothing written.
TEST(OpenFresco, AClientClosingMidHeaderIsSaidToHaveClosed) {
    const std::string dir = tempPath("openfresco_closed");
    fs::create_directories(dir);
    const Child serve = start("serve --protocol openfresco --listen tcp://127.0.0.1:0 --link.timeout 30" +
                                  std::string(kTable) + " --out " + dir + "/serve",
                              dir + "/serve");
    const int port = listeningPort(serve, "tcp");
    {
        Connection c("tcp", port);
        c.send(int32s({1, 1, 1, 0, 1}));  // 20 of the header's 44 bytes
    }
    EXPECT_EQ(finish(serve), 1);
    const std::string err = slurp(serve.err);
    EXPECT_NE(err.find("the client closed the connection after 20 of 44 bytes of its header"),
              std::string::npos)
        << err;
    EXPECT_EQ(err.find("within link.timeout"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir + "/serve"));
}

// Waiting for its client, serve prints the line a client connects with
// (OpenSees's GenericClient element; OpenFresco's ShadowSite for the site
// variant) and gives up after openfresco.accept_timeout: exit 1, the key
// named, nothing written.
TEST(OpenFresco, ServePrintsTheClientsLineAndBoundsItsWaitForOne) {
    const std::string dir = tempPath("openfresco_accept");
    fs::remove_all(dir);
    fs::create_directories(dir);
    struct Case {
        std::string scheme, variant, line;
    };
    for (const Case& k :
         {Case{"tcp", "element", "OpenSees:   element genericClient 1 -node 2 -dof 1 -server PORT 127.0.0.1"},
          Case{"udp", "site", "OpenFresco: expSite ShadowSite 3 \"127.0.0.1\" PORT -udp"}}) {
        const std::string base = dir + "/" + k.variant;
        const Child serve = start("serve --protocol openfresco --listen " + k.scheme +
                                      "://127.0.0.1:0 --openfresco.variant " + k.variant +
                                      " --openfresco.tag 3 --openfresco.accept_timeout 0.5" +
                                      std::string(kTable) + " --out " + base + "_run",
                                  base);
        const int port = listeningPort(serve, k.scheme);
        EXPECT_EQ(finish(serve, 60), 1) << k.variant;
        const std::string out = slurp(serve.out);
        std::string line = k.line;
        line.replace(line.find("PORT"), 4, std::to_string(port));
        EXPECT_NE(out.find("\n" + line + "\n"), std::string::npos) << out;
        const std::string err = slurp(serve.err);
        EXPECT_NE(err.find("an OpenFresco client did not connect within openfresco.accept_timeout = 0.5 s "
                           "(nothing written)"),
                  std::string::npos)
            << err;
        EXPECT_FALSE(fs::exists(base + "_run")) << k.variant;
    }
    fs::remove_all(dir);
}

namespace {

constexpr int kCarTables = 4;
constexpr const char* kCarTable =
    " --specimen car --tables 4 --controller drc --engine reference --chirp.duration 1.5";

/// Table j's trial (0-based): the 2 mm sine scaled per table, so that a
/// trial or a force in the wrong table's place shows.
double carTrial(long k, int j) { return (1.0 - 0.2 * j) * trial(k); }

/// The four tables' trial as the in-process run's reference.
class CarTrial : public ReferenceSource {
public:
    double reference(long, double, const Measurement&) override { return NAN; }
    size_t channels() const override { return kCarTables; }
    void references(long k, double, const Measurement*, double* xr) override {
        for (int j = 0; j < kCarTables; ++j) xr[j] = carTrial(std::min(k, kSteps - 1), j);
    }
};

}  // namespace

// The element variant with n = 4 displacement degrees of freedom drives the
// car on its four tables for 1000 steps: one trial and one force per table
// in table order, the forces each table's interface force F_s,j - m_t,j a_j
// of an in-process run driven by the same trials (recomputed here from its
// measured load cell and acceleration and the table's platen mass), its
// rows the served table's, the stiffness the 4 x 4 diagonal of the tables'
// oil-column stiffnesses. A client of another n is refused with the reason.
TEST(OpenFresco, AFourDofElementClientDrivesTheCarOnFourTablesWithTheInProcessInterfaceForces) {
    const std::string dir = tempPath("openfresco_car");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Child serve = start("serve --protocol openfresco --listen tcp://127.0.0.1:0" +
                                  std::string(kCarTable) + " --out " + dir + "/serve",
                              dir + "/serve");
    const int port = listeningPort(serve, "tcp");
    EXPECT_NE(slurp(serve.out).find("-node 2 3 4 5 -dof 1 -dof 1 -dof 1 -dof 1"), std::string::npos)
        << slurp(serve.out);
    constexpr int n = kCarTables, dataSize = 256;
    std::vector<std::vector<double>> forces;
    std::vector<double> stiffness;
    {
        Connection c("tcp", port);
        c.send(int32s({n, n, n, 0, 1, 0, 0, 0, n, 0, dataSize}));
        std::vector<double> buf(dataSize, 0.0);
        const auto command = [&](int code) {
            buf[0] = code;
            c.send(doubles(buf));
        };
        const auto ask = [&](int code) {
            command(code);
            return toDoubles(c.receive(size_t(dataSize) * 8));
        };
        stiffness = ask(13);
        for (long k = 0; k < kSteps; ++k) {
            std::fill(buf.begin(), buf.end(), 0.0);
            for (int j = 0; j < n; ++j)
                buf[size_t(1 + j)] = carTrial(k, j);    // displacements, then vel, accel
            buf[size_t(1 + 3 * n)] = 1e-3 * double(k);  // time
            command(3);
            const std::vector<double> f = ask(10);
            forces.emplace_back(f.begin(), f.begin() + n);
            command(5);
        }
        command(99);
    }
    ASSERT_EQ(finish(serve), 0) << slurp(serve.err);

    // The in-process run with the same trials.
    const Config cfg = configOf({{"specimen", "car"},
                                 {"tables", "4"},
                                 {"controller", "drc"},
                                 {"engine", "reference"},
                                 {"chirp.duration", "1.5"}});
    const Case inCase = Case::chirp(cfg);
    CarTrial reference;
    RunHooks hooks;
    hooks.reference = &reference;
    const TimeSeries in = inCase.run({}, {}, hooks).series();
    for (int j = 0; j < n; ++j) {
        SCOPED_TRACE("table " + std::to_string(j + 1));
        const double mt = inCase.plant().tableParams(j).platenMass;
        const auto F = in.get("F_actuator_meas_" + std::to_string(j + 1));
        const auto a = in.get("a_table_meas_" + std::to_string(j + 1));
        ASSERT_GT(F.size(), size_t(kSteps));
        // The force of step k is the table's response one sample later.
        for (long k = 0; k < kSteps; ++k)
            ASSERT_EQ(forces[size_t(k)][size_t(j)], F[size_t(k + 1)] - mt * a[size_t(k + 1)]) << "step " << k;
        // k_h = -a32 m_t of the identified table on the diagonal, 0 off it;
        // table.scale = auto is 2 for the car on four tables: twice the
        // piston area and oil volume, twice the one table's stiffness.
        const double kh = 2 * 5.0257e4 * 578.57;
        for (int i = 0; i < n; ++i)
            if (i == j)
                EXPECT_NEAR(stiffness[size_t(j * n + i)], kh, 1e-4 * kh);
            else
                EXPECT_EQ(stiffness[size_t(j * n + i)], 0.0);
    }
    double peak = 0;
    for (const auto& f : forces) peak = std::max(peak, std::abs(f[0]));
    EXPECT_GT(peak, 1.0);  // the tables moved the car

    // The served rows are the in-process run's, up to the DIE.
    const TimeSeries served = TimeSeries::readCsv(dir + "/serve/timeseries.csv");
    ASSERT_EQ(long(served.rows()), kSteps + 1);
    const std::string inCsv = dir + "/inproc.csv";
    in.writeCsv(inCsv);
    const TimeSeries inText = TimeSeries::readCsv(inCsv);
    for (const auto& col : inText.columns()) {
        const auto x = served.get(col), y = inText.get(col);
        for (long k = 0; k < kSteps; ++k) ASSERT_EQ(x[size_t(k)], y[size_t(k)]) << col << " row " << k;
    }
    const auto m = parseJson(slurp(dir + "/serve/metrics.json"));
    EXPECT_EQ(m.at("ended").at("by"), "openfresco.die");
    EXPECT_EQ(m.at("openfresco").at("degrees_of_freedom").get<int>(), n);

    // One displacement against four tables: refused with the reason, nothing written.
    const Child refused = start("serve --protocol openfresco --listen tcp://127.0.0.1:0" +
                                    std::string(kCarTable) + " --out " + dir + "/refused",
                                dir + "/refused");
    {
        Connection c("tcp", listeningPort(refused, "tcp"));
        c.send(int32s({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, dataSize}));
        EXPECT_THROW(c.receive(8), std::runtime_error);  // closed, no answer
    }
    EXPECT_EQ(finish(refused), 1);
    const std::string err = slurp(refused.err);
    EXPECT_NE(err.find("4 displacements, one per table"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir + "/refused"));
    fs::remove_all(dir);
}
