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

std::vector<std::string> measurementChannelsOf(const LinkTables& tables) {
    if (!tables.numbered()) return measurementChannels(tables.massNames);
    std::vector<std::string> c{"t"};
    for (const char* q : {"x_table_meas", "a_table_meas", "F_actuator_meas"})
        for (size_t j = 0; j < tables.tables; ++j) c.push_back(std::string(q) + "_" + std::to_string(j + 1));
    return c;
}

MeasurementChannels::MeasurementChannels(const std::vector<std::string>& channels, const LinkTables& tables)
    : m_masses(tables.numbered() ? 0 : tables.massNames.size()),
      m_tables(tables.numbered() ? tables.tables : 1) {
    const std::vector<std::string> all = measurementChannelsOf(tables);
    for (const auto& name : channels) {
        size_t i = 0;
        while (i < all.size() && all[i] != name) ++i;
        if (i == all.size()) throw std::invalid_argument("the table measures no channel " + name);
        if (i == 0)
            m_fields.push_back({0, -1});
        else if (tables.numbered())  // t, then 3 quantities of T tables each
            m_fields.push_back({(i - 1) % m_tables, -2 - int((i - 1) / m_tables)});
        else
            m_fields.push_back({0, i < 4 ? -1 - int(i) : int(i - 4)});
    }
}

void MeasurementChannels::encode(const Measurement* ys, double* out) const {
    for (size_t i = 0; i < m_fields.size(); ++i) {
        const int f = m_fields[i].quantity;
        const Measurement& y = ys[m_fields[i].table];
        out[i] = f == -1   ? y.t
                 : f == -2 ? y.x_table
                 : f == -3 ? y.a_table
                 : f == -4 ? y.F_actuator
                           : y.a_masses.at(size_t(f));
    }
}

void MeasurementChannels::decode(const double* in, Measurement* ys) const {
    for (size_t j = 0; j < m_tables; ++j) ys[j].a_masses.resize(m_masses);
    for (size_t i = 0; i < m_fields.size(); ++i) {
        const int f = m_fields[i].quantity;
        if (f == -1) {
            for (size_t j = 0; j < m_tables; ++j) ys[j].t = in[i];
            continue;
        }
        Measurement& y = ys[m_fields[i].table];
        (f == -2 ? y.x_table : f == -3 ? y.a_table : f == -4 ? y.F_actuator : y.a_masses[size_t(f)]) = in[i];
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
        // One table's name, or table j's (x_table_meas_2: the car's).
        const auto is = [&name](const std::string& q) {
            return name == q || (name.compare(0, q.size() + 1, q + "_") == 0 &&
                                 name.find_first_not_of("0123456789", q.size() + 1) == std::string::npos);
        };
        const bool displacement = is("x_table_meas"), force = is("F_actuator_meas");
        const double bound = displacement ? kLinkMaxDisplacement
                             : force      ? kLinkMaxForce
                                          : kLinkMaxAcceleration;
        if (!std::isfinite(v)) return BadMeasurement{name, v, bound, said + ", not a finite number"};
        const char* unit = displacement ? " m" : force ? " N" : " m/s^2";
        if (std::fabs(v) > bound)
            return BadMeasurement{name, v, bound,
                                  said + ", beyond the link's bound " + formatExact(bound) + unit};
    }
    return std::nullopt;
}

Fields LinkSession::fields(const std::string& role) const {
    return {{"role", role},
            {"specimen", specimen},
            {"tables", std::to_string(tables)},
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
    // Absent (a substructure written for one table): the quarter vehicle on one table.
    out.specimen = f.count("specimen") ? f.at("specimen") : "quarter";
    if (!validNames({out.specimen}, "specimen", why)) return false;
    try {
        out.tables = f.count("tables") ? size_t(parseInteger("tables", f.at("tables"), 1, 64)) : 1;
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

std::string LinkSession::specimenText() const {
    return specimen + " on " + std::to_string(tables) + (tables == 1 ? " table" : " tables");
}

std::vector<std::string> LinkSession::referenceChannels(const LinkTables& tables) {
    if (!tables.numbered()) return {"x_ref"};
    std::vector<std::string> c;
    for (size_t j = 0; j < tables.tables; ++j) c.push_back("x_ref_" + std::to_string(j + 1));
    return c;
}

std::string LinkSession::differenceFrom(const LinkSession& o) const {
    if (specimen != o.specimen || tables != o.tables)
        return "the specimen is " + specimenText() + " here, " + o.specimenText() + " there";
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
