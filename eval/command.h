#pragma once

// One small object per rsim subcommand: it registers itself and its flags on the command line
// parser, and runs once parsed. eval/cli.cc lists them, one line each; each lives beside the
// code it runs (eval/<name>_command.cc).

#include <memory>
#include <ostream>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "eval/workspace.h"

namespace rsim::eval {

class Command {
 public:
  virtual ~Command() = default;

  // Adds the subcommand and its flags to `app`; returns the subcommand.
  virtual CLI::App* Register(CLI::App& app) = 0;

  // Runs the parsed subcommand and returns its exit code. `command_line` is the whole command
  // as typed (recorded in provenance). May throw rsim::Error and its kinds: RunCli maps them to
  // exit codes (InputError and SceneError 2, others 4).
  virtual int Run(const Workspace& ws, const std::string& command_line, std::ostream& out,
                  std::ostream& err) = 0;

  // False for a command that reads no rsim data (it then gets an empty Workspace).
  virtual bool needs_workspace() const { return true; }
};

// The usual command: its flags fill an Options struct, and once parsed `run` gets it, with
// Options::command_line set to the whole command when Options has one.
template <typename Options>
struct CommandSpec {
  const char* name = "";
  const char* help = "";
  void (*flags)(CLI::App& command, Options& options) = nullptr;
  int (*run)(const Workspace& ws, Options& options, std::ostream& out, std::ostream& err) = nullptr;
  bool needs_workspace = true;
};

template <typename Options>
class OptionsCommand : public Command {
 public:
  explicit OptionsCommand(CommandSpec<Options> spec) : spec_(std::move(spec)) {}
  CLI::App* Register(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(spec_.name, spec_.help);
    spec_.flags(*command, options_);
    return command;
  }
  int Run(const Workspace& ws, const std::string& command_line, std::ostream& out,
          std::ostream& err) override {
    if constexpr (requires { options_.command_line = command_line; })
      options_.command_line = command_line;
    return spec_.run(ws, options_, out, err);
  }
  bool needs_workspace() const override { return spec_.needs_workspace; }

 private:
  CommandSpec<Options> spec_;
  Options options_;
};

template <typename Options>
std::unique_ptr<Command> MakeCommand(CommandSpec<Options> spec) {
  return std::make_unique<OptionsCommand<Options>>(std::move(spec));
}

std::unique_ptr<Command> MakeValidateCommand();
std::unique_ptr<Command> MakeListCommand();
std::unique_ptr<Command> MakeSchemaCommand();
std::unique_ptr<Command> MakeCheckCommand();
std::unique_ptr<Command> MakeRunCommand();
std::unique_ptr<Command> MakeRenderCommand();
std::unique_ptr<Command> MakeEvalCommand();
std::unique_ptr<Command> MakeMergeCommand();
std::unique_ptr<Command> MakeGateCommand();
std::unique_ptr<Command> MakeNightlyCommand();
std::unique_ptr<Command> MakeBenchCommand();
std::unique_ptr<Command> MakeCollectCommand();
std::unique_ptr<Command> MakePolicyCommand();

// "--renderer": auto | gpu | cpu, shared by the commands that render.
void AddRendererOption(CLI::App& command, std::string& renderer);

}  // namespace rsim::eval
