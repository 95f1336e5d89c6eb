#pragma once
// The keys of wall-clock pacing (realtime*), of the link between the
// substructures (link.*) and of the OpenFresco server (openfresco.*):
// declared once here (ParamList), read by the run API (pacing) and by the
// link's two sides (docs/LINK.md, docs/PARAMETERS.md).
//
//   realtime            off   on: sample k starts at t0 + k T_s on CLOCK_MONOTONIC (Pacer.h)
//   realtime.overrun    count count | stop: an overrun (a period's work past its
//                             deadline) is counted, or stops the run as an
//                             interlock (reason realtime.overrun, exit 3)
//   realtime.priority   0     0: the normal scheduler; 1..99: ask for SCHED_FIFO
//                             at this priority and mlockall (said plainly when refused)
//   link.mode           lockstep  lockstep: each side waits for the other (exact);
//                             realtime: the table paced at its clock, a late
//                             target held and counted
//   link.timeout        0.5   [s] without a message from the peer: the watchdog
//                             (table: hold, ramp the target to rest, stop; the
//                             other side: stop); exit 3, data kept
//   link.ramp_time      0.05  [s] the table's ramp of the target to rest after the watchdog
//   link.wait           0.5   [-] realtime: the fraction of a sample period the
//                             table waits for that sample's target
//   link.resend         0.1   [s] lockstep: the table sends a sample's measurements
//                             again after this long without its target (a lost datagram)
//   openfresco.variant  element  element | site (docs/LINK.md)
//   openfresco.tag      1     the site variant's tag of this server [-]
//   openfresco.accept_timeout 0  how long serve waits for the client to connect [s]; 0: no bound

#include <string>
#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"

namespace vrths {

enum class OverrunPolicy { Count, Stop };
constexpr NamedValue<OverrunPolicy> kOverrunPolicies[] = {{OverrunPolicy::Count, "count"},
                                                          {OverrunPolicy::Stop, "stop"}};

struct RealtimeParams {
    bool enabled = false;                          // realtime
    OverrunPolicy overrun = OverrunPolicy::Count;  // realtime.overrun
    long priority = 0;                             // realtime.priority (0: normal scheduling)
    static RealtimeParams fromConfig(const Config& cfg) { return params().read(cfg); }
    static const ParamList<RealtimeParams>& params();
};

enum class LinkMode { Lockstep, Realtime };
constexpr NamedValue<LinkMode> kLinkModes[] = {{LinkMode::Lockstep, "lockstep"},
                                               {LinkMode::Realtime, "realtime"}};

struct LinkParams {
    LinkMode mode = LinkMode::Lockstep;  // link.mode
    double timeout = 0.5;                // link.timeout [s]
    double rampTime = 0.05;              // link.ramp_time [s]
    double wait = 0.5;                   // link.wait [-] of a sample period
    double resend = 0.1;                 // link.resend [s]
    static LinkParams fromConfig(const Config& cfg) { return params().read(cfg); }
    static const ParamList<LinkParams>& params();
};

enum class OpenFrescoVariant { Element, Site };
constexpr NamedValue<OpenFrescoVariant> kOpenFrescoVariants[] = {{OpenFrescoVariant::Element, "element"},
                                                                 {OpenFrescoVariant::Site, "site"}};

struct OpenFrescoParams {
    OpenFrescoVariant variant = OpenFrescoVariant::Element;  // openfresco.variant
    long tag = 1;                                            // openfresco.tag
    double acceptTimeout = 0;                                // openfresco.accept_timeout [s]; 0: no bound
    static OpenFrescoParams fromConfig(const Config& cfg) { return params().read(cfg); }
    static const ParamList<OpenFrescoParams>& params();
};

/// Every key above, in the order `vrths config` lists them.
std::vector<ParamSpec> linkParameterSpecs();

}  // namespace vrths
