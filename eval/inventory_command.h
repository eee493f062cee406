#pragma once

// The inventory commands, `rsim validate`, `rsim list` and `rsim schema` (eval/cli.cc registers
// them).

#include <ostream>
#include <string>
#include <vector>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct ValidateOptions {
  std::vector<std::string> files;  // default: every in-tree manifest, robot file and suite
  std::string as;                  // "manifest" | "robot" | "suite"; default: from the path
  bool explain = false;            // print each manifest normalised
};
void AddValidateFlags(CLI::App& command, ValidateOptions& options);
// Every file is read, each error printed as file:line:col; returns 0, or 2 when any is invalid.
int ValidateCommand(const Workspace& ws, const ValidateOptions& options, std::ostream& out,
                    std::ostream& err);

// `rsim list` and `rsim schema` take one word, checked by CLI11 against their choices.
struct WhatOptions {
  std::string what;
};
void AddListFlags(CLI::App& command, WhatOptions& options);
int ListCommand(const Workspace& ws, const WhatOptions& options, std::ostream& out,
                std::ostream& err);
void AddSchemaFlags(CLI::App& command, WhatOptions& options);
int SchemaCommand(const Workspace& ws, const WhatOptions& options, std::ostream& out,
                  std::ostream& err);

}  // namespace rsim::eval
