// The inventory commands: `rsim validate`, `rsim list`, `rsim schema`.

#include "eval/inventory_command.h"

#include <filesystem>
#include <iomanip>

#include "core/error.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "manifest/manifest.h"
#include "manifest/robot_description.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

enum class DocumentKind { kManifest, kRobot, kSuite };

// What a file is, from where it lives: robot.yaml, eval/suites/*.yaml, else a manifest.
DocumentKind GuessKind(const fs::path& file) {
  if (file.filename() == "robot.yaml" || file.filename().string().ends_with("_robot.yaml")) {
    return DocumentKind::kRobot;
  }
  if (file.parent_path().filename() == "suites") return DocumentKind::kSuite;
  return DocumentKind::kManifest;
}

}  // namespace

int ValidateCommand(const Workspace& ws, const ValidateOptions& options, std::ostream& out,
                    std::ostream& err) {
  std::vector<fs::path> files(options.files.begin(), options.files.end());
  if (files.empty()) {
    // Everything in-tree: skills, robots, suites.
    for (const auto& f : ws.SkillManifests()) files.push_back(f);
    for (const auto& f : ws.RobotFiles()) files.push_back(f);
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(ws.suites_dir(), ec)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
  }
  const manifest::ManifestContext context = ws.ManifestContext();
  int failed = 0;
  for (const fs::path& file : files) {
    DocumentKind kind = GuessKind(file);
    if (options.as == "manifest") kind = DocumentKind::kManifest;
    if (options.as == "robot") kind = DocumentKind::kRobot;
    if (options.as == "suite") kind = DocumentKind::kSuite;
    try {
      switch (kind) {
        case DocumentKind::kManifest: {
          const manifest::LoadedManifest loaded = manifest::LoadManifest(file, context);
          if (options.explain) out << manifest::ExplainManifest(loaded).dump(2) << '\n';
          out << "ok  " << file.string() << "  (skill " << loaded.manifest.name << ")\n";
          break;
        }
        case DocumentKind::kRobot: {
          const manifest::LoadedRobot loaded = manifest::LoadRobot(file);
          out << "ok  " << file.string() << "  (robot " << loaded.robot.name << ")\n";
          break;
        }
        case DocumentKind::kSuite: {
          const manifest::LoadedSuite loaded = manifest::LoadSuite(file, ws.embodiments().names());
          out << "ok  " << file.string() << "  (suite " << loaded.suite.id << ")\n";
          break;
        }
      }
    } catch (const InputError& e) {
      ++failed;
      err << e.what() << '\n';
      out << "FAIL " << file.string() << "  (" << e.diagnostics().size() << " error"
          << (e.diagnostics().size() == 1 ? "" : "s") << ")\n";
    }
  }
  out << files.size() - failed << " of " << files.size() << " files valid\n";
  return failed == 0 ? kExitOk : kExitBadInput;
}

int ListCommand(const Workspace& ws, const WhatOptions& options, std::ostream& out, std::ostream&) {
  const std::string& what = options.what;
  if (what == "skills") {
    const manifest::ManifestContext context = ws.ManifestContext();
    for (const auto& file : ws.SkillManifests()) {
      const std::string dir = file.parent_path().filename().string();
      try {
        const auto loaded = manifest::LoadManifest(file, context);
        std::string tags;
        for (const auto& t : loaded.manifest.embodiment_tags) tags += (tags.empty() ? "" : ",") + t;
        out << std::left << std::setw(22) << dir << ' ' << std::setw(10)
            << loaded.manifest.model_family.value_or(loaded.manifest.kind) << ' ' << std::setw(16)
            << tags << ' ' << loaded.manifest.weights_uri.value_or("-") << '\n';
      } catch (const InputError& e) {
        out << std::left << std::setw(22) << dir << " INVALID (" << e.diagnostics().size()
            << " errors; rsim validate " << file.string() << ")\n";
      }
    }
  } else if (what == "embodiments") {
    for (const embodiments::Embodiment& e : ws.embodiments().embodiments()) {
      std::string tasks;
      for (const auto& t : e.tasks) tasks += (tasks.empty() ? "" : ",") + std::string(t.name);
      out << std::left << std::setw(16) << e.name << ' ' << std::setw(32) << tasks << ' '
          << ws.EmbodimentDir(e.name).string() << '\n';
    }
  } else if (what == "suites") {
    for (const auto& loaded : manifest::LoadSuites(ws.suites_dir(), ws.embodiments().names())) {
      const auto& s = loaded.suite;
      std::string tasks;
      for (const auto& t : s.tasks) tasks += (tasks.empty() ? "" : ",") + t;
      out << std::left << std::setw(30) << s.id << ' ' << std::setw(14) << s.embodiment << ' '
          << std::setw(24) << tasks << ' ' << s.episodes << " episodes from seed " << s.base_seed
          << '\n';
    }
  }
  return kExitOk;
}

int SchemaCommand(const Workspace& ws, const WhatOptions& options, std::ostream& out,
                  std::ostream&) {
  const std::string& what = options.what;
  if (what == "manifest") {
    out << manifest::ManifestJsonSchema(manifest::SuiteIds(ws.suites_dir()),
                                        ws.embodiments().names())
               .dump(2)
        << '\n';
  }
  if (what == "robot") out << manifest::RobotJsonSchema().dump(2) << '\n';
  if (what == "suite") out << manifest::SuiteJsonSchema(ws.embodiments().names()).dump(2) << '\n';
  return kExitOk;
}

void AddValidateFlags(CLI::App& c, ValidateOptions& o) {
  c.add_option("files", o.files, "Files to validate");
  c.add_option("--as", o.as, "Treat every file as this kind")
      ->check(CLI::IsMember({"manifest", "robot", "suite"}));
  c.add_flag("--explain", o.explain,
             "Print each manifest normalised: defaults, derived fields, resolved weights");
}

void AddListFlags(CLI::App& c, WhatOptions& o) {
  c.add_option("what", o.what, "skills | embodiments | suites")
      ->required()
      ->check(CLI::IsMember({"skills", "embodiments", "suites"}));
}

void AddSchemaFlags(CLI::App& c, WhatOptions& o) {
  c.add_option("what", o.what, "manifest | robot | suite")
      ->required()
      ->check(CLI::IsMember({"manifest", "robot", "suite"}));
}

}  // namespace rsim::eval
