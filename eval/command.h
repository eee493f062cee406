#pragma once

// One small object per rsim subcommand: it registers itself and its flags on the command line
// parser, and runs once parsed. eval/cli.cc lists them; each lives beside the code it runs
// (eval/<name>_command.{h,cc}, which declares its Make<Name>Command()).

#include <memory>
#include <ostream>
#include <string>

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

// The usual command: `flags` registers its flags into an Options struct, and once parsed `run`
// gets it, with Options::command_line set to the whole command when Options has one.
template <typename Options>
using FlagsFunction = void (*)(CLI::App& command, Options& options);
template <typename Options>
using RunFunction = int (*)(const Workspace& ws, const Options& options, std::ostream& out,
                            std::ostream& err);

template <typename Options>
class OptionsCommand : public Command {
 public:
  OptionsCommand(const char* name, const char* help, FlagsFunction<Options> flags,
                 RunFunction<Options> run, bool needs_workspace)
      : name_(name), help_(help), flags_(flags), run_(run), needs_workspace_(needs_workspace) {}
  CLI::App* Register(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(name_, help_);
    flags_(*command, options_);
    return command;
  }
  int Run(const Workspace& ws, const std::string& command_line, std::ostream& out,
          std::ostream& err) override {
    if constexpr (requires { options_.command_line = command_line; })
      options_.command_line = command_line;
    return run_(ws, options_, out, err);
  }
  bool needs_workspace() const override { return needs_workspace_; }

 private:
  const char* name_;
  const char* help_;
  FlagsFunction<Options> flags_;
  RunFunction<Options> run_;
  bool needs_workspace_;
  Options options_;
};

// `needs_workspace` false: the command reads no rsim data (see Command::needs_workspace).
template <typename Options>
std::unique_ptr<Command> MakeCommand(const char* name, const char* help,
                                     FlagsFunction<Options> flags, RunFunction<Options> run,
                                     bool needs_workspace = true) {
  return std::make_unique<OptionsCommand<Options>>(name, help, flags, run, needs_workspace);
}

// "--renderer": auto | gpu | cpu, shared by the commands that render.
void AddRendererOption(CLI::App& command, std::string& renderer);
// "--policy-mapping": a served policy's observation mapping, one of policies::RemoteMappings().
void AddPolicyMappingOption(CLI::App& command, std::string& mapping);

}  // namespace rsim::eval
