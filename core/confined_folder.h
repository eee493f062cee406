#pragma once

// Folders rsim does not trust: a skill folder (its manifest, weights, encoder, test I/O, eval
// records) and a custom scene's folder. A path inside such a folder may be a link, a chain of
// links, or a link to a directory; what counts is the file that is opened. Every read and write
// here resolves the path with links followed, checks the resolved path of the opened descriptor
// (not the string) against the folder's own resolved path, and refuses anything outside with the
// path and where it points. Nothing is read or written before that check passes.

#include <cstdint>
#include <filesystem>
#include <string>

namespace rsim {

// An open file descriptor, closed on destruction.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd();

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

// The absolute path the kernel holds for an open descriptor (links resolved), or empty.
std::filesystem::path DescriptorPath(int fd);

class ConfinedFolder {
 public:
  // `folder` may itself be reached through a link: the folder is what it resolves to. `kind`
  // names it in messages ("skill folder", "scene folder"). Throws rsim::InputError if it is not
  // an existing directory.
  explicit ConfinedFolder(const std::filesystem::path& folder, std::string kind = "skill folder");

  // The folder as given, and as resolved (absolute, links followed).
  const std::filesystem::path& given() const { return given_; }
  const std::filesystem::path& resolved() const { return resolved_; }
  const std::string& kind() const { return kind_; }

  // True when `resolved_path` (absolute, links already followed) is the folder or inside it.
  bool Contains(const std::filesystem::path& resolved_path) const;

  // Paths given to the methods below are relative to the folder (not to the working directory),
  // or absolute.
  //
  // Opens `file` for reading. `where` names the reference
  // in messages (e.g. "rskill.yaml:4:14: weights_uri"; default: the file). Throws
  // rsim::InputError when the file is missing (a dangling link names its target), resolves
  // outside the folder (the message gives the path and where it points), is not a regular file
  // (a FIFO or device is refused without being opened for reading, so nothing blocks), or cannot
  // be opened. The descriptor is open for reading.
  UniqueFd OpenForReading(const std::filesystem::path& file, const std::string& where = {}) const;

  // Reads `file` whole, through OpenForReading. Throws rsim::InputError as above, or when the
  // file is larger than `max_bytes`.
  std::string Read(const std::filesystem::path& file, std::int64_t max_bytes,
                   const std::string& where = {}) const;

  // The resolved path of `file`, checked as OpenForReading checks it (the file must exist).
  std::filesystem::path Resolve(const std::filesystem::path& file,
                                const std::string& where = {}) const;

  // Opens the directory `dir` (relative to the folder; "" is the folder itself) for
  // writing files into, creating it inside the folder when it is missing and `create` is set.
  // Throws rsim::InputError when it resolves outside the folder or is not a directory, and
  // rsim::Error when it cannot be created or opened.
  UniqueFd OpenDirectory(const std::filesystem::path& dir, bool create,
                         const std::string& where = {}) const;

  // Checks that `name` inside the directory `dir_fd` (from OpenDirectory) may be replaced: it is
  // absent, or a regular file, or a link that resolves inside the folder. Throws
  // rsim::InputError naming the path and where it points otherwise. `shown` is the path as
  // messages show it.
  void CheckReplaceable(int dir_fd, const std::string& name, const std::string& shown) const;

 private:
  [[noreturn]] void Refuse(const std::string& shown, const std::string& where,
                           const std::string& what, const std::string& got) const;
  std::filesystem::path Absolute(const std::filesystem::path& file) const;

  std::filesystem::path given_;
  std::filesystem::path resolved_;
  std::string kind_;
};

}  // namespace rsim
