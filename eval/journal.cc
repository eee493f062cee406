#include "eval/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "eval/fault_injection.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kName = "journal.jsonl";

[[noreturn]] void Bad(const fs::path& file, int line, std::string what, std::string got,
                      std::string expected) {
  Diagnostic d;
  d.file = file.string();
  d.line = line;
  d.column = line > 0 ? 1 : 0;  // a journal error is about a whole line
  d.what = std::move(what);
  d.got = std::move(got);
  d.expected = std::move(expected);
  throw InputError({d});
}

int OpenForAppend(const fs::path& file, bool truncate) {
  WriteStep("open " + file.string());
  const int fd = ::open(file.c_str(),
                        O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd < 0) throw Error("cannot open " + file.string() + ": " + std::strerror(errno));
  return fd;
}

}  // namespace

JournalContents ReadJournal(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) Bad(file, 0, "no journal to resume", file.string(), "a folder an `rsim eval` wrote");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  JournalContents contents;
  std::size_t start = 0;
  int line = 0;
  while (start < text.size()) {
    ++line;
    const std::size_t end = text.find('\n', start);
    const bool last = end == std::string::npos || end + 1 == text.size();
    const std::string body =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    if (end == std::string::npos || j.is_discarded() || !j.is_object()) {
      if (last) {
        // What a crash mid-append leaves behind: drop it.
        contents.torn_tail = true;
        break;
      }
      Bad(file, line, "malformed journal line (not the last, so not a torn append)",
          body.substr(0, 80), "one JSON object per line");
    }
    if (line == 1) {
      if (!j.contains("journal")) {
        Bad(file, 1, "the first line is not a journal identity", body.substr(0, 80),
            "{\"journal\": 1, ...}");
      }
      contents.identity = std::move(j);
    } else {
      contents.episodes.push_back(EpisodeFromJson(j, file.string() + ":" + std::to_string(line)));
    }
    contents.intact_bytes = end + 1;
    start = end + 1;
  }
  if (contents.identity.is_null()) {
    Bad(file, 1, "the journal has no identity line", "an empty file", "{\"journal\": 1, ...}");
  }
  return contents;
}

std::unique_ptr<Journal> Journal::Start(const fs::path& out_dir, const nlohmann::json& identity) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const fs::path file = out_dir / kName;
  std::unique_ptr<Journal> journal(new Journal(file, OpenForAppend(file, /*truncate=*/true)));
  journal->WriteLine(identity.dump());
  return journal;
}

std::unique_ptr<Journal> Journal::Resume(const fs::path& out_dir, const nlohmann::json& identity,
                                         std::vector<EpisodeRecord>* done) {
  const fs::path file = out_dir / kName;
  JournalContents contents = ReadJournal(file);
  for (const auto& [key, value] : identity.items()) {
    const nlohmann::json& theirs =
        contents.identity.contains(key) ? contents.identity[key] : nlohmann::json();
    if (theirs != value) {
      Bad(file, 1, "the journal is of another run: '" + key + "' differs", theirs.dump(),
          value.dump() + " (this run's); resume with the same skill, suite, policy and options");
    }
  }
  if (contents.torn_tail) {
    // Appending after a torn line would glue the next record onto it.
    WriteStep("truncate " + file.string());
    if (::truncate(file.c_str(), static_cast<off_t>(contents.intact_bytes)) != 0) {
      throw Error("cannot cut the torn last line off " + file.string() + ": " +
                  std::strerror(errno));
    }
  }
  *done = std::move(contents.episodes);
  return std::unique_ptr<Journal>(new Journal(file, OpenForAppend(file, /*truncate=*/false)));
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::WriteLine(const std::string& text) {
  const std::string line = text + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  // One write() per line (O_APPEND), so a crash leaves whole lines and at most one torn one;
  // chunked only under RSIM_FAULT_CHUNK_BYTES, to give crash tests kill points inside a line.
  const std::size_t chunk = WriteChunkBytes() < 4096 ? WriteChunkBytes() : line.size();
  std::size_t written = 0;
  while (written < line.size()) {
    WriteStep("append to " + file_.string());
    const ssize_t n = ::write(fd_, line.data() + written, std::min(chunk, line.size() - written));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error("cannot append to " + file_.string() + ": " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
  WriteStep("fsync " + file_.string());
  if (::fsync(fd_) != 0)
    throw Error("cannot fsync " + file_.string() + ": " + std::strerror(errno));
}

void Journal::Append(const EpisodeRecord& record) { WriteLine(EpisodeToJson(record).dump()); }

void Journal::Quiesce() { std::lock_guard<std::mutex> lock(mutex_); }

}  // namespace rsim::eval
