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

/// The parts joined by `sep` ("" for none).
std::string join(const std::vector<std::string>& parts, const std::string& sep);

/// `text` made safe to print on one line: tabs and line breaks become a
/// space, other control characters and bytes that are not valid UTF-8 become
/// '?'; longer than `maxChars` characters (code points), it is cut to
/// maxChars - 3 of them followed by "...". A message that quotes input (a
/// line of a binary file given as --config) stays one short, printable line.
std::string oneLine(const std::string& text, std::size_t maxChars = std::string::npos);

/// The number of single-character edits (insertion, deletion, substitution,
/// or swap of two neighbours: the optimal string alignment distance) that
/// turn `a` into `b`, on bytes.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` by editDistance if it is near enough to
/// be a slip of the keyboard: at most 1 edit when up to 4 characters of
/// `word` follow the start it shares with the candidate, 2 up to 8, 3
/// beyond ("controler" is 1 from "controller"; "table.nope" is 3 from
/// "table.kp", too far for its 4 characters after "table."); "" when none
/// is. The first of equally near candidates wins, so callers list the
/// likelier ones first.
std::string nearestName(const std::string& word, const std::vector<std::string>& candidates);

/// " — did you mean 'NAME'?" for the nearest candidate (`prefix` before
/// NAME, e.g. "--"), or "" when none is near: the tail of the messages
/// that refuse an unknown name.
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& prefix = "");

/// The length used for quoted input in messages.
constexpr std::size_t kQuoteChars = 120;

}  // namespace vrths
