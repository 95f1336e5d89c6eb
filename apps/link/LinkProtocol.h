#pragma once
// The vrths link protocol, version 2 (docs/LINK.md): the messages the
// transfer system (`vrths serve`, the table) and the numerical substructure
// (`vrths vbi --link`) exchange, one UDP datagram each, every number
// little-endian, so that a laboratory can write its side in any language.
//
//   offset  size  field
//   0       4     magic "VRTL"
//   4       2     version, uint16 (2)
//   6       2     type, uint16 (MessageType)
//   8       4     seq, uint32: the sender's message counter (0, 1, 2, ... per
//                 message sent, a message sent again gets a new one)
//   12      4     count, uint32: float64 values (measurement, target) or
//                 bytes of UTF-8 text (the others) that follow
//   16      8     sample, int64: the sample index k (-1 outside the run)
//   24      8     timestamp, float64: the sender's clock when sending [s]
//   32      ...   count float64 values, or count bytes of text
//
// Text payloads are lines `key=value`. The reader (decodeMessage) is the
// one place outside bytes enter: it refuses (never throws on) anything
// that is not exactly one such message, saying which of the counted
// problems it is.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vrths {

/// 2: the handshake carries the specimen and its tables, the channels one
/// table's or several tables' (numbered); 1 carried the quarter vehicle's one table.
constexpr uint16_t kLinkVersion = 2;
constexpr size_t kLinkHeaderBytes = 32;
/// The largest message either side sends or accepts [bytes]: 1020 channels,
/// or 8160 bytes of text. A longer datagram is "oversized".
constexpr size_t kLinkMaxMessageBytes = 8192;
constexpr size_t kLinkMaxChannels = (kLinkMaxMessageBytes - kLinkHeaderBytes) / 8;

enum class MessageType : uint16_t {
    Hello = 1,        ///< substructure -> table: the session it asks for (text)
    Welcome = 2,      ///< table -> substructure: the session agreed (text)
    Refuse = 3,       ///< table -> substructure: why not (text, `reason=`)
    Measurement = 4,  ///< table -> substructure: y[k] in the agreed channels (values)
    Target = 5,       ///< substructure -> table: x_r[k] and its signals (values)
    Bye = 6,          ///< either way: the run ended (text, `status=`, `message=`)
};
const char* messageTypeName(MessageType type);

struct LinkMessage {
    uint16_t version = kLinkVersion;
    MessageType type = MessageType::Bye;
    uint32_t seq = 0;
    int64_t sample = -1;
    double timestamp = 0;
    std::vector<double> values;  ///< measurement, target
    std::string text;            ///< hello, welcome, refuse, bye
};

/// What decodeMessage found wrong (each is counted by the link's sides).
enum class MessageProblem {
    None,
    Oversized,     ///< longer than kLinkMaxMessageBytes
    Malformed,     ///< no magic, shorter than its header, a count that does not match the length, an unknown
                   ///< type
    WrongVersion,  ///< well formed, another version
};
const char* messageProblemName(MessageProblem problem);

struct DecodedMessage {
    MessageProblem problem = MessageProblem::None;
    std::string detail;  ///< one line for a person when problem != None
    LinkMessage message;
};

/// Decodes one datagram of `length` bytes of which `data` holds
/// min(length, kLinkMaxMessageBytes) (a receive with MSG_TRUNC gives the
/// whole length of a cut datagram). Never throws.
DecodedMessage decodeMessage(const unsigned char* data, size_t length);
/// The bytes of a message (values or text by its type).
std::vector<unsigned char> encodeMessage(const LinkMessage& message);

/// key=value lines (in order; keys unique) as text, and back. parseFields
/// returns false and says why for text that is not such lines.
using Fields = std::vector<std::pair<std::string, std::string>>;
std::string fieldsText(const Fields& fields);
bool parseFields(const std::string& text, std::map<std::string, std::string>& out, std::string& why);

/// Comma-separated names, and back (empty text: none).
std::string joinNames(const std::vector<std::string>& names);
std::vector<std::string> splitNames(const std::string& text);

}  // namespace vrths
