#include "eval/matrix.h"

#include <algorithm>
#include <iomanip>

#include "eval/check_command.h"
#include "eval/cli.h"
#include "manifest/vocabulary.h"
#include "manifest/yaml_document.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Strings(const YAML::Node& node) {
  std::vector<std::string> out;
  if (node && node.IsSequence()) {
    for (const auto& item : node) out.push_back(item.Scalar());
  }
  return out;
}

}  // namespace

std::vector<MatrixCell> CheckMatrix(const Workspace& ws, const fs::path& expected_file) {
  const manifest::YamlDocument doc = manifest::LoadYamlFile(expected_file);
  std::vector<MatrixCell> cells;
  for (const auto& manifest_file : ws.SkillManifests()) {
    const std::string skill = manifest_file.parent_path().filename().string();
    const YAML::Node spec = doc.root[skill];
    if (!spec) {
      ThrowInputError(expected_file.string(), "no expectation for skill '" + skill + "'",
                      "an entry per skill under rskills/");
    }
    const std::vector<std::string> compatible = Strings(spec["compatible"]);
    const std::vector<std::string>& embodiments = ws.embodiments().names();
    for (const std::string& named : compatible) {
      if (std::find(embodiments.begin(), embodiments.end(), named) == embodiments.end()) {
        ThrowUnknownChoice(expected_file.string(),
                           skill + ": compatible names an embodiment rsim does not register", named,
                           embodiments);
      }
    }
    // One row per skill, one column per registered embodiment.
    for (const std::string& embodiment : embodiments) {
      MatrixCell cell{skill, embodiment};
      cell.expected_compatible =
          std::find(compatible.begin(), compatible.end(), embodiment) != compatible.end();
      if (!cell.expected_compatible) {
        cell.expected = Strings(spec["default_reasons"]);
        const YAML::Node reasons = spec["reasons"];
        if (reasons && reasons.IsMap() && reasons[embodiment]) {
          for (const auto& extra : Strings(reasons[embodiment])) cell.expected.push_back(extra);
        }
      }
      CheckOptions options;
      options.skill = manifest_file.string();
      options.embodiment = embodiment;
      const manifest::CompatibilityReport report = RunCheck(ws, options);
      cell.compatible = report.ok();
      for (const manifest::Check* c : report.failures()) cell.failed.push_back(c->subject);
      cell.matches = cell.compatible == cell.expected_compatible;
      if (!cell.matches) {
        cell.why = cell.compatible ? "compatible, expected incompatible"
                                   : "incompatible, expected compatible";
      }
      for (const std::string& reason : cell.expected) {
        const bool found =
            std::any_of(cell.failed.begin(), cell.failed.end(),
                        [&](const std::string& s) { return s.rfind(reason, 0) == 0; });
        if (!found) {
          cell.matches = false;
          cell.why += (cell.why.empty() ? "" : "; ") + std::string("expected reason '") + reason +
                      "' is not among the failed checks";
        }
      }
      cells.push_back(std::move(cell));
    }
  }
  return cells;
}

int CheckAllCommand(const Workspace& ws, const fs::path& expected, std::ostream& out) {
  const std::vector<MatrixCell> cells = CheckMatrix(ws, expected);
  std::vector<std::string> embodiments;
  for (const auto& c : cells) {
    if (std::find(embodiments.begin(), embodiments.end(), c.embodiment) == embodiments.end()) {
      embodiments.push_back(c.embodiment);
    }
  }
  // The first column fits the longest skill name (the *-cartesian skills are longer than 30).
  std::size_t name_width = 30;
  for (const auto& c : cells) name_width = std::max(name_width, c.skill.size() + 2);
  const int first = static_cast<int>(name_width);
  out << std::left << std::setw(first) << "skill \\ embodiment";
  for (const auto& e : embodiments) out << std::setw(16) << e;
  out << '\n';
  std::string row_skill;
  int mismatches = 0;
  for (const auto& c : cells) {
    if (c.skill != row_skill) {
      if (!row_skill.empty()) out << '\n';
      out << std::setw(first) << c.skill;
      row_skill = c.skill;
    }
    std::string mark = c.compatible ? "ok" : "-";
    if (!c.matches) {
      mark += " (!)";
      ++mismatches;
    }
    out << std::setw(16) << mark;
  }
  out << "\n\nok: compatible; -: incompatible; (!): differs from " << expected.string() << '\n';
  for (const auto& c : cells) {
    if (!c.matches)
      out << "MISMATCH " << c.skill << " on " << c.embodiment << ": " << c.why << '\n';
  }
  out << cells.size() - mismatches << " of " << cells.size() << " verdicts as expected\n";
  return mismatches == 0 ? kExitOk : kExitGateFailed;
}

}  // namespace rsim::eval
