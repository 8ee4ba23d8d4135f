// Files: hashing, source identity, the project's atomic writer, and package read/write.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>
#include <utility>

#include <xxhash.h>

#include "byte_order.h"
#include "caustics/formats/package_io.h"

namespace caustics::formats {
namespace fs = std::filesystem;

namespace {

std::string hex16(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

std::string errnoText(int err) {
  return std::error_code(err, std::generic_category()).message();
}

// Owns a POSIX file descriptor; close errors on the normal path are checked by closeChecked().
class Fd {
 public:
  explicit Fd(int fd) : m_fd(fd) {}
  Fd(Fd&& other) noexcept : m_fd(std::exchange(other.m_fd, -1)) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd& operator=(Fd&&) = delete;
  ~Fd() {
    if (m_fd >= 0) ::close(m_fd);
  }
  int get() const { return m_fd; }
  // Returns errno of a failed close (0 on success); the descriptor is released either way.
  int closeChecked() {
    const int fd = m_fd;
    m_fd = -1;
    return ::close(fd) == 0 ? 0 : errno;
  }

 private:
  int m_fd;
};

// Opens a regular file; `sizeHint` gets its size at open time (the file may still change).
Fd openForReading(const fs::path& path, uint64_t* sizeHint = nullptr) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + errnoText(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw std::runtime_error("cannot stat " + path.string() + ": " + errnoText(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(path.string() + " is not a regular file");
  if (sizeHint) *sizeHint = static_cast<uint64_t>(st.st_size);
  return fd;
}

// Reads up to `n` bytes, retrying on EINTR; returns 0 at end of file.
size_t readSome(const Fd& fd, const fs::path& path, uint8_t* out, size_t n) {
  for (;;) {
    const ssize_t got = ::read(fd.get(), out, n);
    if (got >= 0) return static_cast<size_t>(got);
    if (errno != EINTR)
      throw std::runtime_error("cannot read " + path.string() + ": " + errnoText(errno));
  }
}

std::vector<uint8_t> readFileBytes(const fs::path& path) {
  uint64_t sizeHint = 0;
  Fd fd = openForReading(path, &sizeHint);
  std::vector<uint8_t> bytes;
  constexpr size_t kChunk = 1 << 20;
  bytes.reserve(sizeHint + kChunk);
  for (;;) {
    const size_t old = bytes.size();
    bytes.resize(old + kChunk);
    const size_t got = readSome(fd, path, bytes.data() + old, kChunk);
    bytes.resize(old + got);
    if (got == 0) return bytes;
  }
}

struct Xxh3StateDeleter {
  void operator()(XXH3_state_t* s) const { XXH3_freeState(s); }
};

}  // namespace

uint64_t hashBytes(std::span<const uint8_t> bytes, uint64_t seed) {
  return XXH3_64bits_withSeed(bytes.data(), bytes.size(), seed);
}

uint64_t hashFile(const fs::path& path, uint64_t* sizeOut) {
  Fd fd = openForReading(path);
  std::unique_ptr<XXH3_state_t, Xxh3StateDeleter> state(XXH3_createState());
  if (!state || XXH3_64bits_reset_withSeed(state.get(), 0) != XXH_OK)
    throw std::runtime_error("cannot hash " + path.string() + ": XXH3 state allocation failed");
  std::vector<uint8_t> buffer(1 << 20);
  uint64_t total = 0;
  for (;;) {
    const size_t got = readSome(fd, path, buffer.data(), buffer.size());
    if (got == 0) break;
    XXH3_64bits_update(state.get(), buffer.data(), got);
    total += got;
  }
  if (sizeOut) *sizeOut = total;
  return XXH3_64bits_digest(state.get());
}

uint64_t combinedSourceHash(const std::vector<SourceFile>& files) {
  std::vector<uint8_t> bytes;
  for (const SourceFile& f : files) {
    detail::appendU32(bytes, static_cast<uint32_t>(f.path.size()));
    bytes.insert(bytes.end(), f.path.begin(), f.path.end());
    detail::appendU64(bytes, f.size);
    detail::appendU64(bytes, f.hash);
  }
  return hashBytes(bytes);
}

SourceFile describeSourceFile(const fs::path& baseDir, const std::string& relativePath) {
  SourceFile f;
  f.path = relativePath;
  f.hash = hashFile(baseDir / relativePath, &f.size);
  return f;
}

std::string checkSourceCurrent(const SourceIdentity& id, const fs::path& baseDir) {
  for (const SourceFile& f : id.files) {
    const fs::path p = baseDir / f.path;
    std::error_code ec;
    if (!fs::exists(p, ec))
      return "missing file " + p.string() + " (a source of the package: re-bake or restore it)";
    uint64_t size = 0;
    uint64_t hash = 0;
    try {
      hash = hashFile(p, &size);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    if (hash != f.hash || size != f.size)
      return f.path + " changed since the package was baked (hash " + hex16(hash) +
             " != " + hex16(f.hash) + ", size " + std::to_string(size) + " vs " +
             std::to_string(f.size) + " bytes)";
  }
  const uint64_t combined = combinedSourceHash(id.files);
  if (combined != id.combinedHash)
    return "the package's combined source hash " + hex16(id.combinedHash) +
           " does not match its file list (" + hex16(combined) + ")";
  return "";
}

void writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes) {
  const std::string target = path.string();
  const std::string base = path.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw std::runtime_error("cannot write " + target + ": not a file name");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");

  // A hidden, unique name beside the target: rename() is only atomic within one file system, and
  // O_EXCL makes concurrent writers (threads, processes, a stale leftover) never share a file.
  static std::atomic<uint64_t> counter{0};
  fs::path tmp;
  int fdValue = -1;
  int err = 0;
  for (int attempt = 0; attempt < 64 && fdValue < 0; ++attempt) {
    tmp = dir / ("." + base + "." + std::to_string(::getpid()) + "-" +
                 std::to_string(counter.fetch_add(1)) + ".tmp");
    fdValue = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    err = errno;
    if (fdValue < 0 && err != EEXIST) break;
  }
  if (fdValue < 0)
    throw std::runtime_error("cannot write " + target + ": cannot create " + tmp.string() + ": " +
                             errnoText(err));
  Fd fd(fdValue);

  auto failAndRemove = [&](const std::string& what) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + target + ": " + what);
  };

  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      fd.closeChecked();
      failAndRemove("writing " + tmp.string() + ": " + errnoText(e));
    }
    done += static_cast<size_t>(n);
  }
  if (const int e = fd.closeChecked(); e != 0)
    failAndRemove("closing " + tmp.string() + ": " + errnoText(e));

  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) failAndRemove("renaming " + tmp.string() + " to it: " + ec.message());
}

void writeFileAtomic(const fs::path& path, const std::string& text) {
  writeFileAtomic(
      path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void writePackage(const Package& pkg, const fs::path& path) {
  std::vector<uint8_t> bytes;
  try {
    bytes = encodePackage(pkg);
    // The reader is the one definition of a valid package: never write one it would refuse.
    decodePackage(bytes, path.string());
  } catch (const PackageError& e) {
    throw std::runtime_error(std::string("refusing to write an invalid package: ") + e.what());
  } catch (const std::length_error& e) {
    throw std::runtime_error("cannot write " + path.string() + ": " + e.what());
  }
  writeFileAtomic(path, bytes);
}

Package readPackage(const fs::path& path) {
  const std::vector<uint8_t> bytes = readFileBytes(path);
  return decodePackage(bytes, path.string());
}

}  // namespace caustics::formats
