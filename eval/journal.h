#pragma once

// The journal of an `rsim eval` run: OUT/journal.jsonl, append-only, one JSON object per line.
// Line 1 is the run's identity (what must match for a resume); every later line is one finished
// episode (EpisodeToJson), written with one write() and fsync'd before the next episode is
// reported done. A crash can tear only the last line: reading ignores a last line that has no
// newline or does not parse, and a resume cuts it off before appending.

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/results.h"

namespace rsim::eval {

struct JournalContents {
  nlohmann::json identity;
  std::vector<EpisodeRecord> episodes;
  std::uintmax_t intact_bytes = 0;  // the file's length without a torn last line
  bool torn_tail = false;
};

// Reads a journal. Throws rsim::InputError (file:line) when it is missing, when its first line is
// not an identity, or when a line other than the last is malformed (that is not a crash's mark).
JournalContents ReadJournal(const std::filesystem::path& file);

class Journal {
 public:
  // Starts OUT/journal.jsonl afresh (an existing one is replaced) with `identity` as line 1.
  // Throws rsim::Error on an I/O failure.
  static std::unique_ptr<Journal> Start(const std::filesystem::path& out_dir,
                                        const nlohmann::json& identity);
  // Continues OUT/journal.jsonl: its identity must equal `identity` (else rsim::InputError
  // naming the first field that differs, both values); a torn last line is cut off. The
  // finished episodes go to *done. Throws rsim::InputError, rsim::Error.
  static std::unique_ptr<Journal> Resume(const std::filesystem::path& out_dir,
                                         const nlohmann::json& identity,
                                         std::vector<EpisodeRecord>* done);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Appends one finished episode, durably (write + fsync) before returning. Thread-safe.
  // Throws rsim::Error on an I/O failure.
  void Append(const EpisodeRecord& record);
  // Waits for an append in progress to finish. For a watchdog about to end the process.
  void Quiesce();
  const std::filesystem::path& file() const { return file_; }

 private:
  Journal(std::filesystem::path file, int fd) : file_(std::move(file)), fd_(fd) {}
  void WriteLine(const std::string& line);

  std::filesystem::path file_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace rsim::eval
