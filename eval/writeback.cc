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

#include "eval/fault_injection.h"
#include "eval/results.h"
#include "manifest/error.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"
#include "manifest/yaml_document.h"

namespace rsim::eval {
namespace {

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

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temp = path.string() + ".tmp." + std::to_string(::getpid());
  const auto fail = [&](const std::string& what, int fd) {
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw Error("cannot " + what + " " + temp.string() + ": " + std::strerror(saved));
  };
  WriteStep("create " + temp.string());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", -1);
  const std::size_t chunk = WriteChunkBytes();
  std::size_t written = 0;
  while (written < content.size()) {
    const std::size_t want = std::min(chunk, content.size() - written);
    WriteStep("write " + temp.string() + " at " + std::to_string(written));
    const ssize_t n = ::write(fd, content.data() + written, want);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write", fd);
    written += static_cast<std::size_t>(n);
  }
  WriteStep("fsync " + temp.string());
  if (::fsync(fd) != 0) fail("fsync", fd);
  WriteStep("close " + temp.string());
  if (::close(fd) != 0) fail("close", -1);
  WriteStep("rename " + temp.string() + " to " + path.string());
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw Error("cannot rename " + temp.string() + " to " + path.string() + ": " +
                std::strerror(saved));
  }
  // The rename is durable only once the directory entry is on disk.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  WriteStep("fsync directory " + dir.string());
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path RecordResult(const std::filesystem::path& manifest_file,
                                   const std::filesystem::path& suites_dir,
                                   const std::string& suite_id, const nlohmann::json& result) {
  const std::filesystem::path skill_folder = manifest_file.parent_path();
  const double score = result.at("summary").at("score").get<double>();
  // Everything that can refuse runs before the first byte is written.
  const std::string before = ReadFile(manifest_file);
  const std::string after = WithBenchmark(before, suite_id, score);
  manifest::ManifestContext context;
  context.suite_ids = manifest::SuiteIds(suites_dir);
  context.skill_dir = skill_folder;
  manifest::ParseManifest(manifest::LoadYamlString(after, manifest_file.string()), context);
  const std::filesystem::path record = skill_folder / "eval" / (suite_id + ".json");
  WriteJsonAtomically(record, result);
  WriteFileAtomically(manifest_file, after);
  return record;
}

}  // namespace rsim::eval
