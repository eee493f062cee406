#include "core/error.h"

#include <sstream>

#include "core/strings.h"

namespace rsim {
namespace {

std::string JoinFormatted(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.Format();
  }
  return text;
}

}  // namespace

std::string Diagnostic::Format() const {
  std::ostringstream out;
  out << (file.empty() ? "<input>" : file);
  if (line > 0) out << ':' << line << ':' << column;
  out << ": error: ";
  if (!path.empty()) out << path << ": ";
  out << what;
  if (!got.empty()) out << "; got " << got;
  if (!expected.empty()) out << "; expected " << expected;
  if (!hint.empty()) out << "; " << hint;
  return out.str();
}

void ThrowInputError(std::string where, std::string what, std::string expected, std::string hint,
                     std::string got) {
  Diagnostic d;
  d.file = std::move(where);
  d.what = std::move(what);
  d.expected = std::move(expected);
  d.hint = std::move(hint);
  d.got = std::move(got);
  throw InputError({std::move(d)});
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : Error(JoinFormatted(diagnostics)), diagnostics_(std::move(diagnostics)) {}

Diagnostic UnknownChoice(std::string where, std::string what, std::string_view value,
                         const std::vector<std::string>& choices, std::string none) {
  Diagnostic d;
  d.file = std::move(where);
  d.what = std::move(what);
  d.got = "'" + std::string(value) + "'";
  d.expected = choices.empty() ? std::move(none) : "one of " + JoinChoices(choices);
  d.hint = DidYouMean(value, choices);
  return d;
}

void ThrowUnknownChoice(std::string where, std::string what, std::string_view value,
                        const std::vector<std::string>& choices, std::string none) {
  throw InputError(
      {UnknownChoice(std::move(where), std::move(what), value, choices, std::move(none))});
}

}  // namespace rsim
