#pragma once
// Text helpers shared by the readers of INI, study and list values and by the
// messages that quote user input.

#include <cstddef>
#include <string>
#include <vector>

namespace vrths {

/// `text` without leading and trailing ASCII white space (" \t\n\v\f\r").
std::string trim(const std::string& text);

/// The fields of `text` between the separators, each trimmed. N separators
/// give N + 1 fields, so empty fields (also a trailing one, and the single
/// field of an empty text) are kept for the caller to reject.
std::vector<std::string> split(const std::string& text, char sep);

/// `text` made safe to print on one line: tabs and line breaks become a
/// space, other control characters and bytes that are not valid UTF-8 become
/// '?'; longer than `maxChars` characters (code points), it is cut to
/// maxChars - 3 of them followed by "...". A message that quotes input (a
/// line of a binary file given as --config) stays one short, printable line.
std::string oneLine(const std::string& text, std::size_t maxChars = std::string::npos);

/// The length used for quoted input in messages.
constexpr std::size_t kQuoteChars = 120;

}  // namespace vrths
