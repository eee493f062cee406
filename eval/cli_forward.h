#pragma once

// CLI11's types, declared for the headers of eval/<name>_command.h: each declares its command's
// flags function, and including CLI11 itself there would cost every includer seconds of
// compilation. eval/cli.cc, which registers the commands, includes CLI11.

namespace CLI {
class App;
class Option;
}  // namespace CLI
