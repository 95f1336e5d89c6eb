#pragma once
// OpenFrescoServer: vrths's table and specimen as an OpenFresco server
// (`vrths serve --protocol openfresco`, docs/LINK.md "OpenFresco"), so that
// OpenSees (GenericClient), OpenFresco's C client or a remote
// ExperimentalSite drives the simulated laboratory. It is the reference
// source of the table's sampled loop: each trial displacement the client
// sends (command 3) is one sample's target x_r[k], and what the client asks
// for while the loop waits at sample k is answered from the measurements
// y[k] there, i.e. the table's response to the previous trial one sample
// later. With n tables (the car on n = 1, 2 or 4) the client is an element
// of n displacement degrees of freedom, one per table in table order: each
// block below holds n values (table 1 first; time one), the force of table
// j is its interface force F_s,j - m_t,j a_j (the load cell less the
// platen's inertia, as the car's bridge substructure uses it), and the
// stiffness is the n x n diagonal of the tables' oil-column stiffnesses.
// One table:
//   displacement  y.x_table (the LVDT)                               [m]
//   velocity      (x_table[k] - x_table[k-1]) / T_s, measured        [m/s]
//   acceleration  y.a_table                                          [m/s^2]
//   force         the measured interface force, the load cell less the
//                 platen's inertia, y.F_actuator - m_t y.a_table (docs/MODEL.md
//                 section 6; positive upward on the specimen = the element's
//                 resisting force; the weight is the numerical model's load) [N]
//   time          t_k                                                 [s]
//   stiffness     codes 12/13: the oil-column stiffness of the identified
//                 Eq. 5 table, k_h = -a32 m_t (= 4 beta_e A_p^2 / V_t of Eq. 4;
//                 2.908e7 N/m with the defaults)                      [N/m]
//   damping, mass codes 14/15: 0 (the specimen's inertia and damping are
//                 in the measured force)
// n degrees of freedom (the tables), displacement control: anything else is
// refused with the reason (refusalOf) before the run starts.
//
// Wire (read from OpenFresco's and OpenSees's public source; little-endian):
//   element variant: 11 int32 (sizeCtrl[5], sizeDaq[5] of disp, vel, accel,
//     force, time; dataSize), then messages of dataSize float64 both ways,
//     element 0 of a request the command code;
//   site variant: int32 endianness word (TCP), open (256 doubles: [1, tag,
//     version]; answered [0, tag, version]), setup (256 doubles [2, dataSize],
//     then 5 + 5 int32 trial and output sizes), then dataSize-double
//     messages 3, 5, 6 (answered with the output blocks), 99 (answered [4, tag]).
//   TCP: one client, TCP_NODELAY, TCP_QUICKACK re-armed after every receive
//   (a Nagle client's unanswered trial would otherwise wait ~40 ms for our
//   ACK). UDP: the first sender is the client (others ignored); an optional
//   1-byte datagram first is answered with one byte 'b' (OpenSees's
//   handshake); messages may come in several datagrams and replies leave in
//   pieces no larger than the largest datagram the client sent (OpenFresco's
//   C client reads 512-byte pieces).
// Watchdog: no request for link.timeout, or the client gone without die
// (99): the target is ramped to rest and the run stops (RestRamp.h, exit 3).
// die (99) ends the run as agreed: status ok.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "LinkParams.h"
#include "RestRamp.h"
#include "Socket.h"
#include "models/Json.h"
#include "models/Signals.h"

namespace vrths {

/// OpenFresco's command codes (its FrescoGlobals.h, OpenSees's RemoteTest_*).
enum FrescoCommand {
    kFrescoOpen = 1,
    kFrescoSetup = 2,
    kFrescoSetTrialResponse = 3,
    kFrescoExecute = 4,
    kFrescoCommitState = 5,
    kFrescoGetDaqResponse = 6,
    kFrescoGetDisp = 7,
    kFrescoGetVel = 8,
    kFrescoGetAccel = 9,
    kFrescoGetForce = 10,
    kFrescoGetTime = 11,
    kFrescoGetInitialStiff = 12,
    kFrescoGetTangentStiff = 13,
    kFrescoGetDamp = 14,
    kFrescoGetMass = 15,
    kFrescoShutdown = 98,
    kFrescoDie = 99,
};

/// The sizes a client declares, per response kind in OpenFresco's order
/// (disp, vel, accel, force, time), and its message length.
struct FrescoSizes {
    int ctrl[5] = {0, 0, 0, 0, 0};  ///< the trial's (sizeCtrl; the site's sizeTrial)
    int daq[5] = {0, 0, 0, 0, 0};   ///< the answer's (sizeDaq; the site's sizeOut)
    long dataSize = 0;              ///< doubles per message
};
/// The element variant's first message: 11 little-endian int32.
FrescoSizes readElementHeader(const unsigned char* bytes44);
/// "" when vrths serves these sizes for n tables: ctrl {n, 0|n, 0|n, 0,
/// 0|1}, daq each 0|n (time 0|1), 1 + sum ctrl <= dataSize, sum daq <=
/// dataSize, n^2 <= dataSize (the stiffness matrix), dataSize <= 65536;
/// else the reason, one line.
std::string refusalOf(const FrescoSizes& s, size_t n = 1);

class OpenFrescoServer : public ReferenceSource {
public:
    /// What the answers are made from (the specimen on the table and the identified table).
    struct Specimen {
        double platenMass = 0;        ///< the one table's m_t [kg]
        double tangentStiffness = 0;  ///< one table's answer to 12 and 13 [N/m]
        /// The car's tables (n = their number; empty: the one table above):
        /// each platen's mass m_t,j [kg] and oil-column stiffness [N/m].
        std::vector<double> platenMasses, stiffnesses;
        size_t tables() const { return platenMasses.empty() ? 1 : platenMasses.size(); }
    };

    /// Binds the endpoint (tcp:// or udp://; port 0: a free one). Ts [s].
    OpenFrescoServer(Endpoint listen, const OpenFrescoParams& params, const LinkParams& link,
                     Specimen specimen, double Ts);
    ~OpenFrescoServer() override;

    const Endpoint& endpoint() const { return m_endpoint; }
    /// Waits for the client (stopWaiting asked every 0.2 s: false when it
    /// says stop) and reads its set-up; throws std::runtime_error naming
    /// the reason when the client's sizes are refused or its set-up does not
    /// come within link.timeout (the connection is closed).
    bool accept(const std::function<bool()>& stopWaiting);
    const FrescoSizes& sizes() const { return m_sizes; }

    size_t channels() const override { return m_n; }
    /// One table's x_r[k] (channels() = 1).
    double reference(long k, double t, const Measurement& y) override;
    void references(long k, double t, const Measurement* y, double* xr) override;
    /// F_interface (one table), F_interface_1..n (the car's).
    std::vector<std::string> signalNames() const override;
    void signalValues(double* out, size_t n) const override;

    /// metrics.json's "openfresco" object.
    JsonObject metrics() const;

private:
    struct Transport;
    /// Sends the dataSize doubles of m_reply (after `fill` set them).
    void reply();
    /// Trips the ramp from the last trial and gives sample k's targets.
    void stopped(long k, double t, const std::string& reason, const std::string& why, double* xr);
    /// The answers of sample k from every table's measurements (m_response).
    void respond(const Measurement* y);
    /// The reply to a request of `code` that asks for data; false when the client is gone.
    bool answerRequest(int code);

    Endpoint m_endpoint;
    OpenFrescoParams m_params;
    LinkParams m_link;
    Specimen m_specimen;
    double m_Ts;
    std::unique_ptr<Transport> m_transport;
    FrescoSizes m_sizes;
    std::vector<double> m_request, m_reply;
    std::vector<unsigned char> m_bytes;
    size_t m_n = 1;                   // degrees of freedom: the tables
    std::vector<double> m_target;     // the last trial displacements [m]
    std::vector<double> m_previousX;  // x_table of the sample before [m]
    std::vector<double> m_force;      // this sample's interface forces [N]
    std::vector<double> m_response;   // this sample's blocks: disp, vel, accel, force (n each), time
    std::map<int, long> m_commands;   // requests by code
    RestRamp m_ramp;
};

}  // namespace vrths
