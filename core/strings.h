#pragma once

// Small string helpers every layer's messages use: the closest of a set of names to a typo, a
// readable list of choices, and text made safe inside XML or HTML or a POSIX shell's command line.

#include <string>
#include <string_view>
#include <vector>

namespace rsim {

// Suggests the closest of `choices` to `value` when it is a plausible typo (only the case
// differs, or a small optimal-string-alignment distance), else "".
std::string ClosestMatch(std::string_view value, const std::vector<std::string>& choices);

// "did you mean 'X'?" when ClosestMatch finds X, else "".
std::string DidYouMean(std::string_view value, const std::vector<std::string>& choices);

// "a, b or c".
std::string JoinChoices(const std::vector<std::string>& choices);

// `text` with &, <, > and " escaped: safe as XML or HTML text and inside a quoted attribute.
std::string EscapeXml(std::string_view text);

// `text` as one word of a POSIX shell command: in single quotes, each ' written as '\''.
std::string ShellQuote(std::string_view text);

}  // namespace rsim
