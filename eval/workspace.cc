#include "eval/workspace.h"

#include <algorithm>
#include <cstdlib>

#include "manifest/error.h"
#include "manifest/field_reader.h"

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

Workspace Workspace::Discover() {
  if (const char* env = std::getenv("RSIM_ROOT"); env != nullptr && *env != '\0') {
    return Workspace{env};
  }
  return Workspace{RSIM_SOURCE_DIR};
}

std::vector<std::filesystem::path> Workspace::SkillManifests() const {
  return FilesNamed(skills_dir(), "rskill.yaml");
}

std::vector<std::filesystem::path> Workspace::RobotFiles() const {
  return FilesNamed(scenes_dir(), "robot.yaml");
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
  Diagnostic d;
  d.what = "no skill '" + skill + "'";
  d.expected = "a skill under " + skills_dir().string() + " (" + manifest::JoinChoices(names) +
               "), a skill folder, or a path to an rskill.yaml";
  if (std::string near = manifest::ClosestMatch(skill, names); !near.empty()) {
    d.hint = "did you mean '" + near + "'?";
  }
  d.file = "--skill";
  throw InputError({d});
}

}  // namespace rsim::eval
