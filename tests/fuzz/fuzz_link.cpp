// Fuzz harness of the link's reader (apps/link/LinkProtocol.h decodeMessage,
// parseFields, apps/link/LinkSession.h LinkSession::read): any datagram is
// either one message that encodes back to the very same bytes, or refused
// with its problem and a short printable reason; the text of a hello or a
// welcome either reads into a session of valid channel names or is refused
// the same way. Nothing throws.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "FuzzSupport.h"
#include "apps/link/LinkProtocol.h"
#include "apps/link/LinkSession.h"

using namespace vrths;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    DecodedMessage d;
    try {
        d = decodeMessage(data, size);
    } catch (const std::exception& e) {
        fuzz::violated("decodeMessage threw", e.what());
    }
    if (d.problem != MessageProblem::None) {
        fuzz::checkMessage(d.detail);
        return 0;
    }
    const std::vector<unsigned char> back = encodeMessage(d.message);
    if (std::string(back.begin(), back.end()) != bytes)
        fuzz::violated("a message does not encode back", bytes);
    std::map<std::string, std::string> fields;
    std::string why, role;
    if (!parseFields(d.message.text, fields, why)) {
        fuzz::checkMessage(why);
        return 0;
    }
    LinkSession session;
    try {
        if (!LinkSession::read(fields, session, role, why)) {
            fuzz::checkMessage(why);
            return 0;
        }
    } catch (const std::exception& e) {
        fuzz::violated("LinkSession::read threw", e.what());
    }
    for (const auto* list : {&session.measurements, &session.targets})
        if (list->size() > kLinkMaxChannels) fuzz::violated("more channels than a message holds", bytes);
    return 0;
}
