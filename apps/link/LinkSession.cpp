#include "LinkSession.h"

#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

#include "models/Numbers.h"

namespace vrths {

std::vector<std::string> measurementChannels(const std::vector<std::string>& massNames) {
    std::vector<std::string> c{"t", "x_table_meas", "a_table_meas", "F_actuator_meas"};
    for (const auto& m : massNames) c.push_back("a_" + m + "_meas");
    return c;
}

MeasurementChannels::MeasurementChannels(const std::vector<std::string>& channels,
                                         const std::vector<std::string>& massNames)
    : m_masses(massNames.size()) {
    const std::vector<std::string> all = measurementChannels(massNames);
    for (const auto& name : channels) {
        size_t i = 0;
        while (i < all.size() && all[i] != name) ++i;
        if (i == all.size()) throw std::invalid_argument("the table measures no channel " + name);
        m_fields.push_back(i < 4 ? -1 - int(i) : int(i - 4));
    }
}

void MeasurementChannels::encode(const Measurement& y, double* out) const {
    for (size_t i = 0; i < m_fields.size(); ++i) {
        const int f = m_fields[i];
        out[i] = f == -1   ? y.t
                 : f == -2 ? y.x_table
                 : f == -3 ? y.a_table
                 : f == -4 ? y.F_actuator
                           : y.a_masses.at(size_t(f));
    }
}

void MeasurementChannels::decode(const double* in, Measurement& y) const {
    y.a_masses.resize(m_masses);
    for (size_t i = 0; i < m_fields.size(); ++i) {
        const int f = m_fields[i];
        (f == -1   ? y.t
         : f == -2 ? y.x_table
         : f == -3 ? y.a_table
         : f == -4 ? y.F_actuator
                   : y.a_masses[size_t(f)]) = in[i];
    }
}

std::optional<BadMeasurement> badMeasurementOf(const std::vector<std::string>& channels,
                                               const std::vector<double>& values, long sample, double Ts) {
    for (size_t i = 0; i < channels.size() && i < values.size(); ++i) {
        const std::string& name = channels[i];
        const double v = values[i];
        const std::string said = name + " = " + formatExact(v) + " at sample " + std::to_string(sample);
        if (name == "t") {
            const double expected = double(sample) * Ts;
            if (!(std::fabs(v - expected) <= 0.5 * Ts))
                return BadMeasurement{
                    name, v, expected,
                    said + ", not within half a period of its time " + formatExact(expected) + " s"};
            continue;
        }
        const double bound = name == "x_table_meas"      ? kLinkMaxDisplacement
                             : name == "F_actuator_meas" ? kLinkMaxForce
                                                         : kLinkMaxAcceleration;
        if (!std::isfinite(v)) return BadMeasurement{name, v, bound, said + ", not a finite number"};
        const char* unit = name == "x_table_meas" ? " m" : name == "F_actuator_meas" ? " N" : " m/s^2";
        if (std::fabs(v) > bound)
            return BadMeasurement{name, v, bound,
                                  said + ", beyond the link's bound " + formatExact(bound) + unit};
    }
    return std::nullopt;
}

Fields LinkSession::fields(const std::string& role) const {
    return {{"role", role},
            {"mode", nameOf(kLinkModes, mode)},
            {"rate_hz", formatExact(rateHz)},
            {"samples", std::to_string(samples)},
            {"measurements", joinNames(measurements)},
            {"targets", joinNames(targets)}};
}

namespace {

bool validNames(const std::vector<std::string>& names, const std::string& what, std::string& why) {
    if (names.size() > kLinkMaxChannels) {
        why = what + ": more than " + std::to_string(kLinkMaxChannels) + " channels";
        return false;
    }
    std::set<std::string> seen;
    for (const auto& n : names) {
        bool ok = !n.empty() && n.size() <= 64;
        for (unsigned char c : n) ok = ok && (std::isalnum(c) || c == '_');
        if (!ok) {
            why = what + ": '" + n.substr(0, 64) + "' is no channel name ([A-Za-z0-9_], at most 64)";
            return false;
        }
        if (!seen.insert(n).second) {
            why = what + ": " + n + " twice";
            return false;
        }
    }
    return true;
}

}  // namespace

bool LinkSession::read(const std::map<std::string, std::string>& f, LinkSession& out, std::string& role,
                       std::string& why) {
    for (const char* key : {"role", "mode", "rate_hz", "samples", "measurements", "targets"})
        if (!f.count(key)) {
            why = std::string("no field ") + key;
            return false;
        }
    role = f.at("role");
    try {
        out.mode = valueOf(kLinkModes, "mode", f.at("mode"));
        out.rateHz = parseReal("rate_hz", f.at("rate_hz"));
        out.samples = parseInteger("samples", f.at("samples"), 1, 100000000);
    } catch (const std::exception& e) {
        why = e.what();
        return false;
    }
    out.measurements = splitNames(f.at("measurements"));
    out.targets = splitNames(f.at("targets"));
    return validNames(out.measurements, "measurements", why) && validNames(out.targets, "targets", why);
}

std::string LinkSession::differenceFrom(const LinkSession& o) const {
    if (mode != o.mode)
        return std::string("link.mode is ") + nameOf(kLinkModes, mode) + " here, " +
               nameOf(kLinkModes, o.mode) + " there";
    if (rateHz != o.rateHz)
        return "control.rate_hz is " + formatExact(rateHz) + " here, " + formatExact(o.rateHz) + " there";
    if (samples != o.samples)
        return "the run has " + std::to_string(samples) + " samples here, " + std::to_string(o.samples) +
               " there (the same vbi keys on both sides give the same run)";
    if (measurements != o.measurements) return "the measurement channels differ";
    if (targets != o.targets) return "the target channels differ";
    return "";
}

void LinkCounts::count(MessageProblem p) {
    if (p == MessageProblem::Oversized) ++oversized;
    if (p == MessageProblem::Malformed) ++malformed;
    if (p == MessageProblem::WrongVersion) ++wrongVersion;
}

void LinkCounts::addTo(JsonObject& o) const {
    o.set("sent", sent).set("received", received);
    o.set("oversized", oversized).set("malformed", malformed).set("wrong_version", wrongVersion);
    o.set("out_of_order", outOfOrder).set("foreign", foreign).set("unexpected", unexpected);
    o.set("stale", stale).set("held", held).set("resent", resent).set("lost", lost);
    o.set("bad_measurements", badMeasurements);
}

}  // namespace vrths
