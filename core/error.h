#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rsim {

// The root of every error rsim throws at set-up time (bad input, bad scenes, missing files).
// Nothing throws inside an episode's step loop: there a fault becomes the episode's outcome.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One located problem in an input file. `line` and `column` are 1-based; 0 means unknown.
struct Diagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string path;      // field path inside the document, e.g. "actuators_required[0].kind"
  std::string what;      // what is wrong
  std::string got;       // the offending value as written; empty when there is none
  std::string expected;  // the rule it breaks
  std::string hint;      // optional: "did you mean ...", where to fix

  // "FILE:LINE:COL: error: PATH: WHAT; got GOT; expected EXPECTED; HINT" (absent parts omitted).
  std::string Format() const;
};

// Bad input: one or more diagnostics, all reported at once. what() holds them one per line.
class InputError : public Error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// Throws an InputError with one diagnostic that has no file position (command-line arguments,
// lookups): `where` names the flag or file, e.g. "--embodiment".
[[noreturn]] void ThrowInputError(std::string where, std::string what, std::string expected,
                                  std::string hint = {}, std::string got = {});

// The one shape of "not one of the choices": `what` (e.g. "no task 'pick' for embodiment
// 'aloha'"), got 'VALUE', expected one of the choices (or `none` when there are none), and a
// "did you mean" for a plausible typo. `where` names the flag or file.
Diagnostic UnknownChoice(std::string where, std::string what, std::string_view value,
                         const std::vector<std::string>& choices,
                         std::string none = "nothing to choose from");
[[noreturn]] void ThrowUnknownChoice(std::string where, std::string what, std::string_view value,
                                     const std::vector<std::string>& choices,
                                     std::string none = "nothing to choose from");

}  // namespace rsim
