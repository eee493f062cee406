#include "manifest/error.h"

#include <sstream>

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

}  // namespace rsim
