#include "eval/workspace.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"
#include "core/strings.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

std::vector<std::filesystem::path> FilesNamed(const std::filesystem::path& dir, const char* name) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_directory() && std::filesystem::is_regular_file(entry.path() / name)) {
      files.push_back(entry.path() / name);
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

Workspace Workspace::Discover(const embodiments::Registry& registry) {
  Workspace ws;
  ws.registry = &registry;
  if (const char* env = std::getenv("RSIM_ROOT"); env != nullptr && *env != '\0') {
    ws.root = env;
    return ws;
  }
  // No source path is compiled in: the data is found from where the executable is.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path share = exe.parent_path().parent_path() / "share" / "rsim";
  if (ec || !std::filesystem::is_directory(share / "embodiments", ec)) {
    throw Error("rsim cannot find its data: no " + (share / "embodiments").string() +
                " beside the executable " + exe.string() +
                "; set RSIM_ROOT to a folder holding embodiments/, rskills/ and eval/suites/");
  }
  // The build tree's share/rsim links the source tree's folders: work in that tree itself, so
  // that paths read as the user knows them. An installed share/rsim holds the folders.
  ws.root = std::filesystem::canonical(share / "embodiments", ec).parent_path();
  if (ec) ws.root = share;
  return ws;
}

std::filesystem::path Workspace::EmbodimentDir(std::string_view name) const {
  const embodiments::Embodiment& e = embodiments().Find(name);  // throws, listing them
  const std::filesystem::path dir = e.data_dir.empty() ? embodiments_dir() / e.name : e.data_dir;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(dir / "robot.yaml", ec)) {
    ThrowInputError("--embodiment",
                    "embodiment '" + e.name + "' is registered but its data is missing",
                    (dir / "robot.yaml").string());
  }
  return dir;
}

manifest::ManifestContext Workspace::ManifestContext() const {
  manifest::ManifestContext context;
  context.suite_ids = manifest::SuiteIds(suites_dir());
  context.embodiments = embodiments().names();
  return context;
}

std::vector<std::filesystem::path> Workspace::SkillManifests() const {
  return FilesNamed(skills_dir(), "rskill.yaml");
}

std::vector<std::filesystem::path> Workspace::RobotFiles() const {
  std::vector<std::filesystem::path> files;
  for (const std::string& name : embodiments().names()) {
    files.push_back(EmbodimentDir(name) / "robot.yaml");
  }
  return files;
}

std::filesystem::path Workspace::ResolveSkill(const std::string& skill) const {
  const std::filesystem::path given(skill);
  std::error_code ec;
  if (std::filesystem::is_regular_file(given, ec)) return given;
  if (std::filesystem::is_directory(given, ec) &&
      std::filesystem::is_regular_file(given / "rskill.yaml", ec)) {
    return given / "rskill.yaml";
  }
  const std::filesystem::path named = skills_dir() / skill / "rskill.yaml";
  if (given.filename() == skill && std::filesystem::is_regular_file(named, ec)) return named;

  std::vector<std::string> names;
  for (const auto& file : SkillManifests()) names.push_back(file.parent_path().filename().string());
  Diagnostic d = UnknownChoice("--skill", "no skill '" + skill + "'", skill, names);
  d.got.clear();
  d.expected = "a skill under " + skills_dir().string() + " (" + JoinChoices(names) +
               "), a skill folder, or a path to an rskill.yaml";
  throw InputError({d});
}

}  // namespace rsim::eval
