#pragma once
// Reading input files without ever blocking on a FIFO or a device, and
// writing output files so that a reader (or a crash, or a failing exit) never
// sees half of them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rsc {

// Opens `path` read-only as a regular file without blocking: O_NONBLOCK (a
// FIFO would block open() until a writer comes) | O_CLOEXEC, then fstat must
// say S_ISREG. Returns the descriptor (blocking mode restored), or -1 with
// `*problem` set to "does not exist", "is a FIFO, not a regular file", "is a
// directory, not a regular file", "is a device, not a regular file", ... or
// "cannot be opened: <strerror>", and `*error` to the errno (ENOENT for a
// missing file, 0 when it exists but is not a regular file).
int openRegularFile(const std::filesystem::path& path, std::string* problem, int* error = nullptr);

// Why `path` is not a regular file that could be opened ("" when it is), by
// stat alone: the same wording as openRegularFile.
std::string regularFileProblem(const std::filesystem::path& path);

// The whole content of the regular file `path`, read through openRegularFile.
// Throws InputError(path, "<what> <problem>") ("mesh file is a FIFO, not a
// regular file") or "cannot read <what>: <strerror>".
std::string readInputFile(const std::filesystem::path& path, const std::string& what = "file");

// Writes `bytes` to a temporary file beside `path`, then renames it into
// place. Throws InputError naming `path` and the reason (strerror) on
// failure, leaving no temporary file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes);

// The files and folders a program writes for one request. Unless commit() is
// called, the destructor removes them (files, then the folders it created,
// innermost first), so that no output survives a failing exit.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // create_directories that remembers which levels it created. Throws
  // InputError(dir, "cannot create the <what> folder: <reason>").
  void createDirectories(const std::filesystem::path& dir, const std::string& what = "output");
  // writeFileAtomically, remembering the file.
  void write(const std::filesystem::path& path, const std::string& bytes);
  // Keep everything written so far; later writes are guarded again.
  void commit();

 private:
  std::vector<std::filesystem::path> files_;
  std::vector<std::filesystem::path> dirs_;
};

}  // namespace rsc
