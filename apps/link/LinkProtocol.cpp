#include "LinkProtocol.h"

#include <algorithm>
#include <cstring>

#include "LittleEndian.h"

namespace vrths {

namespace {

constexpr unsigned char kMagic[4] = {'V', 'R', 'T', 'L'};

using le::getDouble;
using le::getUnsigned;
using le::putDouble;
using le::putUnsigned;

bool carriesValues(MessageType t) { return t == MessageType::Measurement || t == MessageType::Target; }

}  // namespace

const char* messageTypeName(MessageType type) {
    switch (type) {
        case MessageType::Hello:
            return "hello";
        case MessageType::Welcome:
            return "welcome";
        case MessageType::Refuse:
            return "refuse";
        case MessageType::Measurement:
            return "measurement";
        case MessageType::Target:
            return "target";
        case MessageType::Bye:
            return "bye";
    }
    return "?";
}

const char* messageProblemName(MessageProblem problem) {
    switch (problem) {
        case MessageProblem::None:
            return "none";
        case MessageProblem::Oversized:
            return "oversized";
        case MessageProblem::Malformed:
            return "malformed";
        case MessageProblem::WrongVersion:
            return "wrong_version";
    }
    return "?";
}

DecodedMessage decodeMessage(const unsigned char* data, size_t length) {
    DecodedMessage d;
    const auto refuse = [&d](MessageProblem p, std::string why) {
        d.problem = p;
        d.detail = std::move(why);
        return d;
    };
    if (length > kLinkMaxMessageBytes)
        return refuse(MessageProblem::Oversized,
                      std::to_string(length) + " bytes, more than " + std::to_string(kLinkMaxMessageBytes));
    if (length < kLinkHeaderBytes)
        return refuse(MessageProblem::Malformed, std::to_string(length) + " bytes, shorter than the header");
    if (std::memcmp(data, kMagic, 4) != 0) return refuse(MessageProblem::Malformed, "no VRTL magic");
    LinkMessage& m = d.message;
    m.version = uint16_t(getUnsigned(data + 4, 2));
    const uint16_t type = uint16_t(getUnsigned(data + 6, 2));
    m.seq = uint32_t(getUnsigned(data + 8, 4));
    const uint64_t count = getUnsigned(data + 12, 4);
    m.sample = int64_t(getUnsigned(data + 16, 8));
    m.timestamp = getDouble(data + 24);
    // A peer of another version may lay out the rest differently: only its
    // version is read.
    if (m.version != kLinkVersion)
        return refuse(MessageProblem::WrongVersion, "version " + std::to_string(m.version) +
                                                        ", this side speaks " + std::to_string(kLinkVersion));
    if (type < uint16_t(MessageType::Hello) || type > uint16_t(MessageType::Bye))
        return refuse(MessageProblem::Malformed, "unknown type " + std::to_string(type));
    m.type = MessageType(type);
    const size_t payload = length - kLinkHeaderBytes;
    const bool values = carriesValues(m.type);
    if (payload != count * (values ? 8 : 1))
        return refuse(MessageProblem::Malformed, std::string(messageTypeName(m.type)) + " of count " +
                                                     std::to_string(count) + " in " + std::to_string(length) +
                                                     " bytes");
    const unsigned char* p = data + kLinkHeaderBytes;
    if (values) {
        m.values.resize(size_t(count));
        for (size_t i = 0; i < m.values.size(); ++i) m.values[i] = getDouble(p + 8 * i);
    } else {
        m.text.assign(reinterpret_cast<const char*>(p), payload);
    }
    return d;
}

std::vector<unsigned char> encodeMessage(const LinkMessage& m) {
    std::vector<unsigned char> out(kMagic, kMagic + 4);
    const bool values = carriesValues(m.type);
    putUnsigned(out, m.version, 2);
    putUnsigned(out, uint16_t(m.type), 2);
    putUnsigned(out, m.seq, 4);
    putUnsigned(out, values ? m.values.size() : m.text.size(), 4);
    putUnsigned(out, uint64_t(m.sample), 8);
    putDouble(out, m.timestamp);
    if (values)
        for (double v : m.values) putDouble(out, v);
    else
        out.insert(out.end(), m.text.begin(), m.text.end());
    return out;
}

std::string fieldsText(const Fields& fields) {
    std::string text;
    for (const auto& [key, value] : fields) text += key + "=" + value + "\n";
    return text;
}

bool parseFields(const std::string& text, std::map<std::string, std::string>& out, std::string& why) {
    out.clear();
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        start = end + 1;
        if (line.empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string::npos || eq == 0) {
            why = "a line is not key=value";
            return false;
        }
        for (unsigned char c : line)
            if (c < 0x20 || c == 0x7f) {
                why = "a control character in a line";
                return false;
            }
        if (!out.emplace(line.substr(0, eq), line.substr(eq + 1)).second) {
            why = "key " + line.substr(0, eq) + " twice";
            return false;
        }
    }
    return true;
}

std::string joinNames(const std::vector<std::string>& names) {
    std::string text;
    for (const auto& n : names) text += (text.empty() ? "" : ",") + n;
    return text;
}

std::vector<std::string> splitNames(const std::string& text) {
    std::vector<std::string> names;
    size_t start = 0;
    while (start <= text.size() && !text.empty()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        names.push_back(text.substr(start, comma - start));
        start = comma + 1;
    }
    return names;
}

}  // namespace vrths
