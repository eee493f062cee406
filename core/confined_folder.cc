#include "core/confined_folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace rsim {
namespace {

namespace fs = std::filesystem;

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string FileType(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a named pipe";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Where the link at `path` points, as written in it, or empty if `path` is not a link.
std::string LinkText(const fs::path& path) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(path, ec);
  return ec ? std::string() : target.string();
}

}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

fs::path DescriptorPath(int fd) {
  std::error_code ec;
  const fs::path path = fs::read_symlink("/proc/self/fd/" + std::to_string(fd), ec);
  return ec ? fs::path() : path;
}

ConfinedFolder::ConfinedFolder(const fs::path& folder, std::string kind)
    : given_(folder.empty() ? fs::path(".") : folder), kind_(std::move(kind)) {
  std::error_code ec;
  resolved_ = fs::canonical(given_, ec);
  if (ec || !fs::is_directory(resolved_, ec)) {
    ThrowInputError(given_.string(), "the " + kind_ + " is not a directory",
                    "an existing directory", {}, ec ? ec.message() : std::string());
  }
}

bool ConfinedFolder::Contains(const fs::path& resolved_path) const {
  const auto [end, unused] =
      std::mismatch(resolved_.begin(), resolved_.end(), resolved_path.begin(), resolved_path.end());
  return end == resolved_.end();
}

fs::path ConfinedFolder::Absolute(const fs::path& file) const {
  return file.is_absolute() ? file : given_ / file;
}

void ConfinedFolder::Refuse(const std::string& shown, const std::string& where,
                            const std::string& what, const std::string& got) const {
  Diagnostic d;
  d.file = where.empty() ? shown : where;
  d.what = what;
  d.got = got;
  d.expected = "a file inside the " + kind_ + " " + resolved_.string() + " (links followed)";
  throw InputError({d});
}

UniqueFd ConfinedFolder::OpenForReading(const fs::path& file, const std::string& where) const {
  const fs::path path = Absolute(file);
  const std::string shown = path.string();
  // O_PATH opens the name (links followed) without opening the file for I/O, so a FIFO or a
  // device is inspected, never read or blocked on.
  UniqueFd handle(::open(path.c_str(), O_PATH | O_CLOEXEC));
  if (!handle.valid()) {
    const int saved = errno;
    const std::string link = LinkText(path);
    if (saved == ENOENT && !link.empty()) {
      Refuse(shown, where, "a link to a file that does not exist", Quoted(path) + " -> " + link);
    }
    if (saved == ELOOP) Refuse(shown, where, "a loop of links", Quoted(path));
    if (saved == ENOENT) Refuse(shown, where, "no such file", Quoted(path));
    Refuse(shown, where, std::string("cannot open: ") + std::strerror(saved), Quoted(path));
  }
  const fs::path real = DescriptorPath(handle.get());
  if (real.empty()) Refuse(shown, where, "cannot resolve where the path leads", Quoted(path));
  if (!Contains(real)) {
    Refuse(shown, where, "resolves outside the " + kind_, Quoted(path) + " -> " + real.string());
  }
  struct stat st {};
  if (::fstat(handle.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
    Refuse(shown, where, "not a regular file", Quoted(path) + " is " + FileType(st.st_mode));
  }
  // Reopens the very inode that was checked, now for reading.
  UniqueFd fd(::open(("/proc/self/fd/" + std::to_string(handle.get())).c_str(),
                     O_RDONLY | O_CLOEXEC | O_NOCTTY));
  if (!fd.valid()) {
    Refuse(shown, where, std::string("cannot open: ") + std::strerror(errno), Quoted(path));
  }
  return fd;
}

std::string ConfinedFolder::Read(const fs::path& file, std::int64_t max_bytes,
                                 const std::string& where) const {
  const UniqueFd fd = OpenForReading(file, where);
  const std::string shown = Absolute(file).string();
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    Refuse(shown, where, std::string("cannot read: ") + std::strerror(errno), Quoted(shown));
  }
  if (st.st_size > max_bytes) {
    Diagnostic d;
    d.file = where.empty() ? shown : where;
    d.what = "file too large";
    d.got = std::to_string(st.st_size) + " bytes";
    d.expected = "at most " + std::to_string(max_bytes) + " bytes";
    throw InputError({d});
  }
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Refuse(shown, where, std::string("cannot read: ") + std::strerror(errno), shown);
    if (n == 0) break;  // shrank while read: keep what is there
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

fs::path ConfinedFolder::Resolve(const fs::path& file, const std::string& where) const {
  const UniqueFd fd = OpenForReading(file, where);
  return DescriptorPath(fd.get());
}

UniqueFd ConfinedFolder::OpenDirectory(const fs::path& dir, bool create,
                                       const std::string& where) const {
  UniqueFd current(::open(resolved_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!current.valid()) {
    throw Error("cannot open the " + kind_ + " " + resolved_.string() + ": " +
                std::strerror(errno));
  }
  fs::path shown = given_;
  for (const fs::path& part : dir) {
    if (part.empty() || part == ".") continue;
    shown /= part;
    // Each step is opened relative to the last checked directory, links followed, and the
    // directory reached is checked before anything is created in it.
    UniqueFd next(::openat(current.get(), part.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (!next.valid() && errno == ENOENT && create && LinkText(shown).empty()) {
      if (::mkdirat(current.get(), part.c_str(), 0755) != 0 && errno != EEXIST) {
        throw Error("cannot create " + shown.string() + ": " + std::strerror(errno));
      }
      next = UniqueFd(::openat(current.get(), part.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    }
    if (!next.valid()) {
      const int saved = errno;
      const std::string link = LinkText(shown);
      if (!link.empty()) {
        Refuse(shown.string(), where, "a link that does not lead to a directory",
               Quoted(shown) + " -> " + link);
      }
      if (saved == ENOTDIR) Refuse(shown.string(), where, "not a directory", Quoted(shown));
      throw Error("cannot open " + shown.string() + ": " + std::strerror(saved));
    }
    const fs::path real = DescriptorPath(next.get());
    if (real.empty() || !Contains(real)) {
      Refuse(shown.string(), where, "resolves outside the " + kind_,
             Quoted(shown) + " -> " + real.string());
    }
    current = std::move(next);
  }
  return current;
}

void ConfinedFolder::CheckReplaceable(int dir_fd, const std::string& name,
                                      const std::string& shown) const {
  struct stat st {};
  if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;  // absent
  if (S_ISREG(st.st_mode)) return;
  if (!S_ISLNK(st.st_mode)) {
    Refuse(shown, {}, "cannot be replaced by a file",
           Quoted(shown) + " is " + FileType(st.st_mode));
  }
  UniqueFd target(::openat(dir_fd, name.c_str(), O_PATH | O_CLOEXEC));
  const std::string link = LinkText(shown);
  if (!target.valid()) {
    Refuse(shown, {}, "a link to a file that does not exist", Quoted(shown) + " -> " + link);
  }
  const fs::path real = DescriptorPath(target.get());
  if (real.empty() || !Contains(real)) {
    Refuse(shown, {}, "resolves outside the " + kind_, Quoted(shown) + " -> " + real.string());
  }
}

}  // namespace rsim
