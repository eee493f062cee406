#include "eval/cli.h"

#include <CLI/CLI.hpp>

#include <sstream>

#include "core/error.h"
#include "eval/build_info.h"
#include "eval/command.h"
#include "eval/workspace.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

// Every subcommand, one line each, in the order `rsim --help` lists them.
std::vector<std::unique_ptr<Command>> AllCommands() {
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(MakeValidateCommand());
  commands.push_back(MakeListCommand());
  commands.push_back(MakeSchemaCommand());
  commands.push_back(MakeCheckCommand());
  commands.push_back(MakeRunCommand());
  commands.push_back(MakeRenderCommand());
  commands.push_back(MakeEvalCommand());
  commands.push_back(MakeGateCommand());
  commands.push_back(MakeNightlyCommand());
  commands.push_back(MakeMergeCommand());
  commands.push_back(MakeBenchCommand());
  commands.push_back(MakeCollectCommand());
  commands.push_back(MakePolicyCommand());
  return commands;
}

std::string JoinArguments(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
  return line;
}

}  // namespace

void AddRendererOption(CLI::App& command, std::string& renderer) {
  command.add_option("--renderer", renderer, "auto | gpu (fails without one) | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}))
      ->capture_default_str();
}

int RunCli(const std::vector<std::string>& args, const embodiments::Registry& registry,
           std::ostream& out, std::ostream& err) {
  CLI::App app{"rsim: simulation and benchmarking harness for robot-learning policies", "rsim"};
  app.set_version_flag("--version", "rsim " + std::string(RsimVersion()) + " (git " +
                                        std::string(BuildRevision()) + ")");
  app.require_subcommand(1);
  const std::vector<std::unique_ptr<Command>> commands = AllCommands();
  std::vector<CLI::App*> subcommands;
  for (const auto& command : commands) subcommands.push_back(command->Register(app));

  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError& e) {
    std::ostringstream usage_out, usage_err;
    const int code = app.exit(e, usage_out, usage_err);
    out << usage_out.str();
    err << usage_err.str();
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    for (std::size_t i = 0; i < commands.size(); ++i) {
      if (!subcommands[i]->parsed()) continue;
      const Workspace ws =
          commands[i]->needs_workspace() ? Workspace::Discover(registry) : Workspace{{}, &registry};
      return commands[i]->Run(ws, JoinArguments(args), out, err);
    }
  } catch (const InputError& e) {
    err << e.what() << '\n';
    return kExitBadInput;
  } catch (const sim::SceneError& e) {
    err << e.what() << '\n';
    return kExitBadInput;
  } catch (const Error& e) {
    err << "error: " << e.what() << '\n';
    return kExitRuntime;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << '\n';
    return kExitRuntime;
  }
  return kExitBadInput;
}

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return RunCli(args, embodiments::Builtin(), out, err);
}

}  // namespace rsim::eval
