#include "LinkParams.h"

namespace vrths {

const ParamList<RealtimeParams>& RealtimeParams::params() {
    using R = RealtimeParams;
    static const auto list =
        ParamList<R>()
            .flag("realtime", &R::enabled,
                  "on: pace the samples at the wall clock, sample k at t0 + k T_s on CLOCK_MONOTONIC "
                  "(absolute sleeps); per-sample lateness, compute time and slack in timeseries.csv")
            .choice("realtime.overrun", &R::overrun, kOverrunPolicies,
                    "a period's work past its deadline: count it, or stop the run as an interlock (exit 3)")
            .integer("realtime.priority", &R::priority, "-",
                     "0: the normal scheduler; 1-99: ask for SCHED_FIFO at this priority and mlockall "
                     "(a refusal is reported and the run goes on)",
                     ParamCheck::NonNegative, UpperBound{99, false, "SCHED_FIFO priorities are 1 to 99"});
    return list;
}

const ParamList<LinkParams>& LinkParams::params() {
    using L = LinkParams;
    static const auto list =
        ParamList<L>()
            .choice("link.mode", &L::mode, kLinkModes,
                    "lockstep: each side waits for the other (exact, not paced); realtime: the table "
                    "paced at its clock holds the last target when one is late")
            .real("link.timeout", &L::timeout, "s",
                  "without a message from the peer for this long the watchdog stops the run (the table "
                  "ramps its target to rest first); exit 3",
                  ParamCheck::Positive)
            .real("link.ramp_time", &L::rampTime, "s",
                  "the table's ramp of the target from the last one to rest after the watchdog tripped",
                  ParamCheck::NonNegative)
            .real("link.wait", &L::wait, "-",
                  "realtime: the fraction of a sample period the table waits for that sample's target",
                  ParamCheck::Positive, UpperBound{1.0, false, "a fraction of the sample period, at most 1"})
            .real("link.resend", &L::resend, "s",
                  "lockstep: the table sends a sample's measurements again after this long without its "
                  "target (a lost datagram); 0: never",
                  ParamCheck::NonNegative);
    return list;
}

const ParamList<OpenFrescoParams>& OpenFrescoParams::params() {
    using O = OpenFrescoParams;
    static const auto list =
        ParamList<O>()
            .choice("openfresco.variant", &O::variant, kOpenFrescoVariants,
                    "the OpenFresco protocol served: element (GenericClient, the C client: 11 integers, "
                    "then dataSize doubles) or site (ShadowExpSite: open, setup, trial, daq)")
            .integer("openfresco.tag", &O::tag, "-",
                     "site variant: the tag this server answers open and die with")
            .real("openfresco.accept_timeout", &O::acceptTimeout, "s",
                  "how long vrths serve waits for the OpenFresco client to connect (exit 1, nothing "
                  "written, when none did); 0: no bound",
                  ParamCheck::NonNegative);
    return list;
}

std::vector<ParamSpec> linkParameterSpecs() {
    std::vector<ParamSpec> specs = RealtimeParams::params().specs();
    for (const auto* list : {&LinkParams::params().specs(), &OpenFrescoParams::params().specs()})
        specs.insert(specs.end(), list->begin(), list->end());
    return specs;
}

}  // namespace vrths
