#include "rsc/cache/cache_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "byte_io.h"
#include "rsc/cache/cache_error.h"
#include "rsc/cache/format.h"

namespace rsc {
namespace {

using cache_detail::appendBytes;
using cache_detail::appendPod;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be packed");
static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(std::int32_t), "int must be 32 bits");

std::string hostName() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  std::string host(buf);
  // Keep the temp name a plain file name whatever the host is called.
  for (char& c : host) {
    if (c == '/' || c == '\0') c = '_';
  }
  return host;
}

[[noreturn]] void ioError(const std::filesystem::path& path, const std::string& step, int err) {
  throw CacheError(CacheErrorKind::kIo, path.string(),
                   "cannot write cache: " + step + ": " + std::strerror(err));
}

bool parseUnsigned(const std::string& s, unsigned long long& out) {
  if (s.empty() || s.size() > 19) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<unsigned>(c - '0');
  }
  return true;
}

// Temp files are "<name>.tmp.<host>.<pid>.<n>". One whose process is gone on
// this host will never be renamed: remove it. Other hosts' files (a shared
// file system under a cluster scheduler) are left alone, since their pids mean
// nothing here. Best effort: errors are ignored, readers never open temp files.
void removeStaleTemps(const std::filesystem::path& path, const std::string& host) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::string prefix = path.filename().string() + ".tmp." + host + ".";
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos) continue;
    unsigned long long pid = 0, counter = 0;
    if (!parseUnsigned(rest.substr(0, dot), pid) || !parseUnsigned(rest.substr(dot + 1), counter)) {
      continue;
    }
    if (pid == 0 || pid > static_cast<unsigned long long>(INT_MAX)) continue;
    // Our own pid may have a commit in flight on another thread.
    if (static_cast<pid_t>(pid) == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      std::error_code rm_ec;
      std::filesystem::remove(it->path(), rm_ec);
    }
  }
}

struct TempFile {
  std::filesystem::path path;
  int fd = -1;
  bool keep = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!keep && !path.empty()) ::unlink(path.c_str());
  }
};

}  // namespace

void removeStaleCacheTemps(const std::filesystem::path& path) {
  removeStaleTemps(path, hostName());
}

CacheWriter::CacheWriter(const Fingerprint& fingerprint, std::uint32_t format_version)
    : fingerprint_(fingerprint), format_version_(format_version) {}

void CacheWriter::beginSection(const std::string& name) {
  if (section_open_) {
    throw std::logic_error("CacheWriter::beginSection('" + name + "') while section '" +
                           sections_.back().name + "' is open");
  }
  if (name.empty() || name.size() > cache_format::kMaxSectionNameLength) {
    throw std::logic_error("CacheWriter: section name must have 1 to 255 bytes");
  }
  for (const Section& s : sections_) {
    if (s.name == name) throw std::logic_error("CacheWriter: duplicate section '" + name + "'");
  }
  sections_.push_back({name, {}});
  section_open_ = true;
}

void CacheWriter::endSection() {
  if (!section_open_) throw std::logic_error("CacheWriter::endSection with no open section");
  section_open_ = false;
}

std::vector<std::uint8_t>& CacheWriter::open(const char* what) {
  if (!section_open_) {
    throw std::logic_error(std::string("CacheWriter::") + what + " with no open section");
  }
  return sections_.back().payload;
}

void CacheWriter::putU8(std::uint8_t v) { appendPod(open("putU8"), v); }
void CacheWriter::putBool(bool v) {
  appendPod(open("putBool"), static_cast<std::uint8_t>(v ? 1 : 0));
}
void CacheWriter::putU32(std::uint32_t v) { appendPod(open("putU32"), v); }
void CacheWriter::putU64(std::uint64_t v) { appendPod(open("putU64"), v); }
void CacheWriter::putI32(std::int32_t v) { appendPod(open("putI32"), v); }
void CacheWriter::putI64(std::int64_t v) { appendPod(open("putI64"), v); }
void CacheWriter::putF64(double v) { appendPod(open("putF64"), v); }

void CacheWriter::putString(const std::string& s) {
  auto& out = open("putString");
  appendPod(out, static_cast<std::uint64_t>(s.size()));
  appendBytes(out, s.data(), s.size());
}

void CacheWriter::putU8Vector(const std::vector<std::uint8_t>& v) {
  auto& out = open("putU8Vector");
  appendPod(out, static_cast<std::uint64_t>(v.size()));
  appendBytes(out, v.data(), v.size());
}

void CacheWriter::putI32Vector(const std::vector<std::int32_t>& v) {
  auto& out = open("putI32Vector");
  appendPod(out, static_cast<std::uint64_t>(v.size()));
  appendBytes(out, v.data(), v.size() * sizeof(std::int32_t));
}

void CacheWriter::putU64Vector(const std::vector<std::uint64_t>& v) {
  auto& out = open("putU64Vector");
  appendPod(out, static_cast<std::uint64_t>(v.size()));
  appendBytes(out, v.data(), v.size() * sizeof(std::uint64_t));
}

void CacheWriter::putF64Vector(const std::vector<double>& v) {
  auto& out = open("putF64Vector");
  appendPod(out, static_cast<std::uint64_t>(v.size()));
  appendBytes(out, v.data(), v.size() * sizeof(double));
}

void CacheWriter::putVector3(const Eigen::Vector3d& v) {
  appendBytes(open("putVector3"), v.data(), 3 * sizeof(double));
}

void CacheWriter::putVectorX(const Eigen::VectorXd& v) {
  auto& out = open("putVectorX");
  appendPod(out, static_cast<std::uint64_t>(v.size()));
  appendBytes(out, v.data(), static_cast<std::size_t>(v.size()) * sizeof(double));
}

void CacheWriter::putMatrixX(const Eigen::MatrixXd& m) {
  auto& out = open("putMatrixX");
  appendPod(out, static_cast<std::uint64_t>(m.rows()));
  appendPod(out, static_cast<std::uint64_t>(m.cols()));
  // MatrixXd is column-major and contiguous.
  appendBytes(out, m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
}

void CacheWriter::putVector3List(const std::vector<Eigen::Vector3d>& points) {
  auto& out = open("putVector3List");
  appendPod(out, static_cast<std::uint64_t>(points.size()));
  appendBytes(out, points.data(), points.size() * sizeof(Eigen::Vector3d));
}

void CacheWriter::putPose(const Pose& X) {
  auto& out = open("putPose");
  double d[12];
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) d[3 * c + r] = X.matrix()(r, c);
  }
  for (int r = 0; r < 3; ++r) d[9 + r] = X.matrix()(r, 3);
  appendBytes(out, d, sizeof d);
}

void CacheWriter::putMesh(const TriangleMesh& mesh) {
  auto& out = open("putMesh");
  appendPod(out, static_cast<std::uint64_t>(mesh.vertices.size()));
  appendBytes(out, mesh.vertices.data(), mesh.vertices.size() * sizeof(Eigen::Vector3d));
  appendPod(out, static_cast<std::uint64_t>(mesh.triangles.size()));
  appendBytes(out, mesh.triangles.data(), mesh.triangles.size() * sizeof(std::array<int, 3>));
}

void CacheWriter::putBytes(const void* data, std::size_t size) {
  appendBytes(open("putBytes"), data, size);
}

std::vector<std::uint8_t> CacheWriter::header() const {
  if (section_open_) {
    throw std::logic_error("CacheWriter: section '" + sections_.back().name + "' is still open");
  }
  std::size_t table_size = 0;
  for (const Section& s : sections_) table_size += 4 + s.name.size() + 24;
  const std::uint64_t header_size = cache_format::kPreambleSize + table_size + 8;
  if (header_size > UINT32_MAX) throw std::logic_error("CacheWriter: section table too large");
  std::uint64_t file_size = header_size;
  for (const Section& s : sections_) file_size += s.payload.size();

  std::vector<std::uint8_t> h;
  h.reserve(static_cast<std::size_t>(header_size));
  appendBytes(h, cache_format::kMagic, sizeof cache_format::kMagic);
  appendPod(h, cache_format::kLayoutVersion);
  appendPod(h, format_version_);
  appendPod(h, file_size);
  appendPod(h, static_cast<std::uint32_t>(header_size));
  appendPod(h, static_cast<std::uint32_t>(sections_.size()));
  appendBytes(h, fingerprint_.bytes.data(), fingerprint_.bytes.size());
  appendPod(h, cache_detail::hash64(h.data(), h.size()));

  std::uint64_t offset = header_size;
  for (const Section& s : sections_) {
    appendPod(h, static_cast<std::uint32_t>(s.name.size()));
    appendBytes(h, s.name.data(), s.name.size());
    appendPod(h, offset);
    appendPod(h, static_cast<std::uint64_t>(s.payload.size()));
    appendPod(h, cache_detail::hash64(s.payload.data(), s.payload.size()));
    offset += s.payload.size();
  }
  appendPod(h, cache_detail::hash64(h.data(), h.size()));
  return h;
}

std::uint64_t CacheWriter::totalSize() const {
  std::uint64_t size = cache_format::kPreambleSize + 8;
  for (const Section& s : sections_) size += 4 + s.name.size() + 24 + s.payload.size();
  return size;
}

std::vector<std::uint8_t> CacheWriter::serialize() const {
  std::vector<std::uint8_t> out = header();
  out.reserve(static_cast<std::size_t>(totalSize()));
  for (const Section& s : sections_) appendBytes(out, s.payload.data(), s.payload.size());
  return out;
}

void CacheWriter::setChunkHookForTesting(ChunkHook hook, std::size_t chunk_bytes) {
  chunk_hook_ = std::move(hook);
  chunk_bytes_ = chunk_bytes > 0 ? chunk_bytes : 1;
}

void CacheWriter::commit(const std::filesystem::path& path) const {
  const std::vector<std::uint8_t> head = header();
  const std::uint64_t total = totalSize();

  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) ioError(path, "cannot create directory " + dir.string(), ec.value());

  const std::string host = hostName();
  removeStaleTemps(path, host);

  static std::atomic<unsigned long long> counter{0};
  TempFile tmp;
  tmp.path = path.string() + ".tmp." + host + "." + std::to_string(::getpid()) + "." +
             std::to_string(counter.fetch_add(1));
  for (int attempt = 0; attempt < 2 && tmp.fd < 0; ++attempt) {
    tmp.fd = ::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    // Left by an earlier process that had our pid: its name is ours now.
    if (tmp.fd < 0 && errno == EEXIST && attempt == 0) ::unlink(tmp.path.c_str());
  }
  if (tmp.fd < 0) {
    int err = errno;
    tmp.path.clear();  // not ours to remove
    ioError(path, "cannot create temporary file", err);
  }

  std::uint64_t written = 0;
  auto writeAll = [&](const std::uint8_t* data, std::size_t size) {
    while (size > 0) {
      const std::size_t chunk = std::min(size, chunk_bytes_);
      std::size_t done = 0;
      while (done < chunk) {
        ssize_t n = ::write(tmp.fd, data + done, chunk - done);
        if (n < 0) {
          if (errno == EINTR) continue;
          ioError(path, "write failed", errno);
        }
        done += static_cast<std::size_t>(n);
      }
      data += chunk;
      size -= chunk;
      written += chunk;
      if (chunk_hook_) chunk_hook_(written, total);
    }
  };
  writeAll(head.data(), head.size());
  for (const Section& s : sections_) writeAll(s.payload.data(), s.payload.size());

  // The data must be on disk before the rename makes it the cache, or a power
  // loss could leave a renamed but empty file.
  if (::fsync(tmp.fd) != 0) ioError(path, "fsync failed", errno);
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) ioError(path, "close failed", errno);
  // Never a file over a device, a FIFO or a socket (/dev/null as root).
  struct stat target;
  if (::stat(path.c_str(), &target) == 0 && !S_ISREG(target.st_mode) && !S_ISDIR(target.st_mode))
    throw CacheError(CacheErrorKind::kIo, path.string(),
                     "cannot write cache: not a regular file (a device, a FIFO or a socket is "
                     "never replaced by one)");
  if (::rename(tmp.path.c_str(), path.c_str()) != 0) ioError(path, "rename failed", errno);
  tmp.keep = true;

  // Persist the rename itself. Some file systems refuse fsync on a directory
  // (EINVAL); the rename has still happened atomically, so that is no error.
  int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace rsc
