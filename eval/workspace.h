#pragma once

// Where rsim finds its data (embodiments/, rskills/, eval/suites/), which embodiments it knows
// (the registry), and how a `--skill` argument names a skill.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "embodiments/registry.h"
#include "manifest/manifest.h"

namespace rsim::eval {

struct Workspace {
  std::filesystem::path root;
  // The embodiments this binary knows; their data folders are under embodiments_dir(), unless
  // the registry names another (test binaries with test embodiments).
  const embodiments::Registry* registry = &embodiments::Builtin();

  std::filesystem::path skills_dir() const { return root / "rskills"; }
  std::filesystem::path embodiments_dir() const { return root / "embodiments"; }
  std::filesystem::path suites_dir() const { return root / "eval" / "suites"; }
  const embodiments::Registry& embodiments() const { return *registry; }

  // The data folder of registered embodiment `name`: its registered data_dir, else
  // embodiments_dir()/<name>. Throws rsim::InputError for an unregistered name or a folder
  // without its robot.yaml.
  std::filesystem::path EmbodimentDir(std::string_view name) const;

  // The validation context for manifests in this workspace: its suite ids and the canonical
  // embodiments (the registry's).
  manifest::ManifestContext ManifestContext() const;

  // The workspace of this binary: $RSIM_ROOT if set, else the data installed beside it
  // (<dir of the executable>/../share/rsim: `cmake --install` puts it there, and the build tree
  // has one that links the source folders). Throws rsim::Error when neither holds rsim's data.
  static Workspace Discover(const embodiments::Registry& registry = embodiments::Builtin());

  // Resolves a skill name under rskills/, a skill folder, or a path to an rskill.yaml.
  // Throws rsim::InputError naming the known skills when nothing matches.
  std::filesystem::path ResolveSkill(const std::string& skill) const;

  // Skill folders under rskills/ that hold an rskill.yaml, sorted.
  std::vector<std::filesystem::path> SkillManifests() const;
  // The robot.yaml of every registered embodiment, in registry order.
  std::vector<std::filesystem::path> RobotFiles() const;
};

}  // namespace rsim::eval
