#pragma once
// Reading input files without ever blocking on a FIFO or a device, and
// writing output files so that a reader (or a crash, or a failing exit) never
// sees half of them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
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

// `text` with &, <, > and " escaped, for an XML or HTML element or a
// double-quoted attribute in a file we write (an SRDF snippet, a page).
std::string markupEscape(const std::string& text);

// Writes `bytes` to a temporary file beside `path`, then renames it into
// place. Throws InputError naming `path` and the reason (strerror) on
// failure, leaving no temporary file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes);

// Why `path` cannot be an output file ("" when it can): "is a directory, not
// a file", "is a FIFO, not a regular file", "cannot be made: F is not a
// folder", "cannot be written: F: Permission denied" (F the folder it would
// be written in, or the nearest existing one). By stat and access alone, to
// refuse a destination before anything is written.
std::string outputFileProblem(const std::filesystem::path& path);

// The files and folders a program writes for one request, all or nothing:
// write() puts each file in a temporary beside its place, commit() renames
// them all into place. Unless commit() is called, the destructor removes the
// temporaries and the folders it created (innermost first, only if empty):
// a failing exit leaves no new output and every earlier one as it was.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // create_directories that remembers which levels it created. Throws
  // InputError(dir, "cannot create the <what> folder: <reason>").
  void createDirectories(const std::filesystem::path& dir, const std::string& what = "output");
  // Writes `bytes` to a temporary file beside `path` (InputError naming
  // `path` on failure); `path` itself is untouched until commit().
  void write(const std::filesystem::path& path, const std::string& bytes);
  // Renames every file written so far into place and keeps the folders;
  // later writes are guarded again. Throws InputError naming the file whose
  // rename failed (those before it are in place, the rest removed).
  void commit();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temporary, place
  // Character devices (/dev/null), written in place at commit().
  std::vector<std::pair<std::filesystem::path, std::string>> in_place_;
  std::vector<std::filesystem::path> dirs_;
};

}  // namespace rsc
