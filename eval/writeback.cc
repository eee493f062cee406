#include "eval/writeback.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/confined_folder.h"
#include "core/error.h"
#include "eval/fault_injection.h"
#include "eval/results.h"
#include "eval/rollout.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"
#include "manifest/yaml_document.h"

namespace rsim::eval {
namespace {

// Records hold a few hundred episodes of a few hundred bytes each.
constexpr std::int64_t kMaxRecordBytes = std::int64_t{256} << 20;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start + 1));  // keeps the newline
    start = end + 1;
  }
  return lines;
}

std::string FormatScore(double score) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", score);
  std::string text = buffer;
  if (text.find('.') == std::string::npos && text.find('e') == std::string::npos) text += ".0";
  return text;
}

// A line that starts a new top-level entry: column 0, not blank, not a comment.
bool IsTopLevel(const std::string& line) {
  return !line.empty() && line[0] != ' ' && line[0] != '\t' && line[0] != '#' && line[0] != '\n' &&
         line[0] != '\r';
}

}  // namespace

std::string WithBenchmark(const std::string& text, const std::string& suite_id, double score) {
  const std::vector<std::string> lines = SplitLines(text);
  static const std::regex kKey(R"(^benchmarks\s*:)");
  std::size_t begin = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (std::regex_search(lines[i], kKey)) {
      if (begin != lines.size()) throw Error("the manifest has two top-level benchmarks keys");
      begin = i;
    }
  }
  // Existing entries, read with the YAML parser from the block's own text.
  std::map<std::string, std::string> entries;
  std::size_t end = begin;
  if (begin < lines.size()) {
    end = begin + 1;
    while (end < lines.size() && !IsTopLevel(lines[end])) ++end;
    // Trailing blank and comment lines belong to what follows, not to the block.
    while (end > begin + 1) {
      const std::string& last = lines[end - 1];
      const std::size_t first = last.find_first_not_of(" \t\r\n");
      if (first == std::string::npos || last[first] == '#') {
        --end;
      } else {
        break;
      }
    }
    std::string block;
    for (std::size_t i = begin; i < end; ++i) block += lines[i];
    YAML::Node node;
    try {
      node = YAML::Load(block)["benchmarks"];
    } catch (const YAML::Exception& e) {
      throw Error("cannot read the benchmarks block: " + e.msg);
    }
    if (node && !node.IsNull()) {
      if (!node.IsMap()) throw Error("the benchmarks block is not a mapping");
      for (const auto& kv : node) entries[kv.first.Scalar()] = kv.second.Scalar();
    }
  }
  entries[suite_id] = FormatScore(score);
  std::string block = "benchmarks:\n";
  for (const auto& [key, value] : entries) block += "  " + key + ": " + value + "\n";

  std::string result;
  for (std::size_t i = 0; i < begin && i < lines.size(); ++i) result += lines[i];
  if (begin == lines.size()) {
    if (!result.empty() && result.back() != '\n') result += '\n';
    return result + block;
  }
  result += block;
  for (std::size_t i = end; i < lines.size(); ++i) result += lines[i];
  return result;
}

void WriteFileAtomicallyAt(int dir_fd, const std::string& name, const std::string& content,
                           const std::filesystem::path& shown) {
  // A fresh name, created exclusively and never through a link: a file or link planted at the
  // temporary name makes the create fail instead of writing through it.
  const std::string temp = "." + name + ".tmp." + std::to_string(::getpid()) + "." +
                           std::to_string(SteadyNowNs() & 0xffffff);
  const std::filesystem::path shown_temp = shown.parent_path() / temp;
  bool created = false;
  const auto fail = [&](const std::string& what, int fd) {
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    if (created) ::unlinkat(dir_fd, temp.c_str(), 0);
    throw Error("cannot " + what + " " + shown_temp.string() + ": " + std::strerror(saved));
  };
  WriteStep("create " + shown_temp.string());
  const int fd =
      ::openat(dir_fd, temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", -1);
  created = true;
  const std::size_t chunk = WriteChunkBytes();
  std::size_t written = 0;
  while (written < content.size()) {
    const std::size_t want = std::min(chunk, content.size() - written);
    WriteStep("write " + shown_temp.string() + " at " + std::to_string(written));
    const ssize_t n = ::write(fd, content.data() + written, want);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write", fd);
    written += static_cast<std::size_t>(n);
  }
  WriteStep("fsync " + shown_temp.string());
  if (::fsync(fd) != 0) fail("fsync", fd);
  WriteStep("close " + shown_temp.string());
  if (::close(fd) != 0) fail("close", -1);
  WriteStep("rename " + shown_temp.string() + " to " + shown.string());
  // renameat replaces a link at `name` itself, never the file it points to.
  if (::renameat(dir_fd, temp.c_str(), dir_fd, name.c_str()) != 0) {
    const int saved = errno;
    ::unlinkat(dir_fd, temp.c_str(), 0);
    throw Error("cannot rename " + shown_temp.string() + " to " + shown.string() + ": " +
                std::strerror(saved));
  }
  // The rename is durable only once the directory entry is on disk.
  WriteStep("fsync directory " + shown.parent_path().string());
  ::fsync(dir_fd);
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const UniqueFd dir_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!dir_fd.valid()) {
    throw Error("cannot open the directory " + dir.string() + ": " + std::strerror(errno));
  }
  WriteFileAtomicallyAt(dir_fd.get(), path.filename().string(), content, path);
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

// The two files a record replaces, opened and checked inside the skill folder (links followed):
// the manifest in the folder itself and eval/<suite>.json. `create`: make eval/ if missing.
struct RecordTargets {
  UniqueFd top, records;  // records is invalid when eval/ is missing and !create
  std::string manifest_name, record_name;
  std::filesystem::path record;
};

RecordTargets OpenRecordTargets(const ConfinedFolder& skill,
                                const std::filesystem::path& manifest_file,
                                const std::string& suite_id, bool create) {
  RecordTargets t;
  t.manifest_name = manifest_file.filename().string();
  t.record_name = suite_id + ".json";
  t.record = manifest_file.parent_path() / "eval" / t.record_name;
  t.top = skill.OpenDirectory("", false);
  skill.CheckReplaceable(t.top.get(), t.manifest_name, manifest_file.string());
  std::error_code ec;
  const bool present =
      std::filesystem::exists(std::filesystem::symlink_status(t.record.parent_path(), ec));
  if (present || create) {
    t.records = skill.OpenDirectory("eval", create);
    skill.CheckReplaceable(t.records.get(), t.record_name, t.record.string());
  }
  return t;
}

}  // namespace

void CheckRecordable(const std::filesystem::path& manifest_file, const std::string& suite_id) {
  const ConfinedFolder skill(manifest_file.parent_path());
  skill.Read(manifest_file.filename(), manifest::YamlLimits{}.max_bytes);
  OpenRecordTargets(skill, manifest_file, suite_id, /*create=*/false);
}

std::filesystem::path RecordResult(const std::filesystem::path& manifest_file,
                                   manifest::ManifestContext context, const std::string& suite_id,
                                   const nlohmann::json& result) {
  const ConfinedFolder skill(manifest_file.parent_path());
  const double score = result.at("summary").at("score").get<double>();
  // Everything that can refuse runs before the first byte is written: the manifest is read and
  // both destinations are opened and checked inside the skill folder, links followed.
  const std::string before = skill.Read(manifest_file.filename(), manifest::YamlLimits{}.max_bytes);
  const std::string after = WithBenchmark(before, suite_id, score);
  context.skill_dir = manifest_file.parent_path();
  manifest::ParseManifest(manifest::LoadYamlString(after, manifest_file.string()), context);
  const RecordTargets t = OpenRecordTargets(skill, manifest_file, suite_id, /*create=*/true);
  WriteFileAtomicallyAt(t.records.get(), t.record_name, result.dump(2) + "\n", t.record);
  WriteFileAtomicallyAt(t.top.get(), t.manifest_name, after, manifest_file);
  return t.record;
}

std::vector<std::string> RecordedSuites(const std::filesystem::path& manifest_file) {
  const ConfinedFolder skill(manifest_file.parent_path());
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(skill.given() / "eval", ec))) {
    return {};
  }
  const UniqueFd records = skill.OpenDirectory("eval", false);
  std::vector<std::string> suites;
  for (const auto& entry : std::filesystem::directory_iterator(DescriptorPath(records.get()), ec)) {
    if (entry.path().extension() == ".json") suites.push_back(entry.path().stem().string());
  }
  std::sort(suites.begin(), suites.end());
  return suites;
}

std::optional<nlohmann::json> ReadRecord(const std::filesystem::path& manifest_file,
                                         const std::string& suite_id) {
  const std::filesystem::path file = std::filesystem::path("eval") / (suite_id + ".json");
  std::error_code ec;
  const std::filesystem::path shown = manifest_file.parent_path() / file;
  if (!std::filesystem::exists(std::filesystem::symlink_status(shown, ec))) return std::nullopt;
  const ConfinedFolder skill(manifest_file.parent_path());
  nlohmann::json j =
      nlohmann::json::parse(skill.Read(file, kMaxRecordBytes), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    ThrowInputError(shown.string(), "malformed JSON", "a results file written by rsim");
  }
  return j;
}

}  // namespace rsim::eval
