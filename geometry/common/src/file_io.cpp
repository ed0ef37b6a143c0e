#include "rsc/common/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "rsc/common/error.h"

namespace rsc {
namespace {

// "" for a regular file, else what it is instead.
std::string kindProblem(mode_t mode) {
  if (S_ISREG(mode)) return {};
  const char* kind = S_ISFIFO(mode)                   ? "a FIFO"
                     : S_ISDIR(mode)                  ? "a directory"
                     : S_ISCHR(mode) || S_ISBLK(mode) ? "a device"
                     : S_ISSOCK(mode)                 ? "a socket"
                                                      : "not a plain file";
  return std::string("is ") + kind + ", not a regular file";
}

std::string openProblem(int err) {
  return err == ENOENT || err == ENOTDIR ? std::string("does not exist")
                                         : std::string("cannot be opened: ") + std::strerror(err);
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

int openRegularFile(const std::filesystem::path& path, std::string* problem, int* error) {
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    if (problem) *problem = openProblem(err);
    if (error) *error = err;
    return -1;
  }
  struct stat st;
  std::string why;
  int err = 0;
  if (::fstat(fd, &st) != 0) {
    err = errno;
    why = openProblem(err);
  } else {
    why = kindProblem(st.st_mode);
  }
  if (why.empty()) {
    // Regular files ignore O_NONBLOCK; cleared so readers see plain semantics.
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    return fd;
  }
  ::close(fd);
  if (problem) *problem = why;
  if (error) *error = err;
  return -1;
}

std::string regularFileProblem(const std::filesystem::path& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return openProblem(errno);
  return kindProblem(st.st_mode);
}

std::string readInputFile(const std::filesystem::path& path, const std::string& what) {
  std::string problem;
  Fd file;
  file.fd = openRegularFile(path, &problem);
  if (file.fd < 0) throw InputError(path.string(), what + " " + problem);
  std::string bytes;
  struct stat st;
  if (::fstat(file.fd, &st) == 0 && st.st_size > 0)
    bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path.string(), "cannot read " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

namespace {

// Writes `bytes` to `tmp` (created or truncated). Throws InputError naming
// `path` (the file it stands for), leaving no `tmp`.
void writeTemporary(const std::filesystem::path& tmp, const std::filesystem::path& path,
                    const std::string& bytes) {
  const auto fail = [&](const std::string& step, int err) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw InputError(path.string(), step + ": " + std::strerror(err));
  };
  Fd out;
  out.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out.fd < 0)
    throw InputError(path.string(),
                     std::string("cannot create a temporary file: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(out.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  const int fd = out.fd;
  out.fd = -1;
  if (::close(fd) != 0) fail("write failed", errno);
}

std::filesystem::path temporaryFor(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

// An output that exists and is not a regular file (nor a link to one):
// nothing to rename over. A character device (/dev/null, a terminal) is
// written in place, as a shell redirection would; a FIFO, a socket or a
// block device is refused (InputError naming the path). False when `path`
// is a regular file or does not exist: then it is written atomically.
bool specialOutput(const std::filesystem::path& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode))
    return false;  // a directory: the rename fails and says so
  if (!S_ISCHR(st.st_mode)) throw InputError(path.string(), "output " + kindProblem(st.st_mode));
  return true;
}

void writeInPlace(const std::filesystem::path& path, const std::string& bytes) {
  Fd out;
  out.fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (out.fd < 0)
    throw InputError(path.string(), std::string("cannot be opened: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(out.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path.string(), std::string("write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

// Writes `bytes` to a temp file beside `path`, then renames it into place, so a
// reader never sees a half-written file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  if (path.empty()) throw InputError("", "empty output file name");
  if (specialOutput(path)) return writeInPlace(path, bytes);
  const std::filesystem::path tmp = temporaryFor(path);
  writeTemporary(tmp, path, bytes);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw InputError(path.string(), std::string("cannot rename the temporary file into place: ") +
                                        std::strerror(err));
  }
}

std::string outputFileProblem(const std::filesystem::path& path) {
  if (path.empty()) return "empty output file name";
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(path, ec);
  std::filesystem::path parent = path.parent_path();
  if (std::filesystem::exists(st)) {
    if (std::filesystem::is_directory(st)) return "is a directory, not a file";
    // A character device (/dev/null) is written in place.
    if (!std::filesystem::is_regular_file(st) && !std::filesystem::is_symlink(st) &&
        !std::filesystem::is_character_file(st))
      return regularFileProblem(path);
  } else {
    // The nearest folder that exists, where the missing ones would be made.
    while (!parent.empty() && !std::filesystem::exists(parent, ec)) parent = parent.parent_path();
  }
  if (parent.empty()) parent = ".";
  if (!std::filesystem::is_directory(parent, ec))
    return "cannot be made: " + parent.string() + " is not a folder";
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    return "cannot be written: " + parent.string() + ": " + std::strerror(errno);
  return {};
}

OutputFiles::~OutputFiles() {
  std::error_code ec;
  for (auto it = staged_.rbegin(); it != staged_.rend(); ++it)
    std::filesystem::remove(it->first, ec);
  // Only if empty: a folder we created holds nothing of anyone else's, but
  // remove (not remove_all) keeps that certain.
  for (auto it = dirs_.rbegin(); it != dirs_.rend(); ++it) std::filesystem::remove(*it, ec);
}

void OutputFiles::createDirectories(const std::filesystem::path& dir, const std::string& what) {
  std::vector<std::filesystem::path> missing;
  std::error_code ec;
  for (std::filesystem::path p = dir; !p.empty(); p = p.parent_path()) {
    if (std::filesystem::exists(p, ec)) break;
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (std::filesystem::create_directory(*it, ec)) {
      dirs_.push_back(*it);
    } else if (ec) {
      throw InputError(dir.string(), "cannot create the " + what + " folder: " + ec.message());
    }
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir.string(),
                     "cannot create the " + what + " folder: " +
                         (std::filesystem::exists(dir, ec) ? "a file of that name exists"
                                                           : "it does not appear"));
  }
}

void OutputFiles::write(const std::filesystem::path& path, const std::string& bytes) {
  if (path.empty()) throw InputError("", "empty output file name");
  if (specialOutput(path)) {
    in_place_.emplace_back(path, bytes);  // written at commit()
    return;
  }
  const std::filesystem::path tmp = temporaryFor(path);
  writeTemporary(tmp, path, bytes);
  for (const auto& [t, p] : staged_)
    if (t == tmp) return;  // written again: the same temporary file
  staged_.emplace_back(tmp, path);
}

void OutputFiles::commit() {
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    const auto& [tmp, path] = staged_[i];
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      const std::string name = path.string();
      staged_.erase(staged_.begin(),
                    staged_.begin() + static_cast<std::ptrdiff_t>(i));  // those are in place
      dirs_.clear();  // they hold the files renamed into place
      throw InputError(
          name, std::string("cannot rename the temporary file into place: ") + std::strerror(err));
    }
  }
  staged_.clear();
  dirs_.clear();
  std::vector<std::pair<std::filesystem::path, std::string>> in_place;
  in_place.swap(in_place_);
  for (const auto& [path, bytes] : in_place) writeInPlace(path, bytes);
}

std::string markupEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace rsc
