// AtomicFile: buffered writes to a temporary beside the target, renamed on commit;
// or written through to a pipe, a device or standard output.
#include "peel/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "peel/io/error.hpp"
#include "spool/spool.hpp"

namespace peel::io {

namespace {

// Bytes gathered before one fwrite.
constexpr std::size_t kBufferSize = std::size_t{1} << 20;

// Bytes written between two starts of their writing to disk.
[[maybe_unused]] constexpr std::uint64_t kWritebackChunk = std::uint64_t{32} << 20;

// The text of an errno value.
std::string error_text(int error) { return std::generic_category().message(error); }

// What every temporary's name adds to its target's name.
constexpr std::string_view kTmpMarker = ".peel-tmp-";

// Characters after the marker: mkstemp's XXXXXX.
constexpr std::size_t kTmpSuffix = 6;

// A named temporary older than this is left over from a killed process.
constexpr auto kStaleAge = std::chrono::hours(1);

// Raises the error every failed write, flush, sync or close reports.
[[noreturn]] void throw_write_failed(const std::string& path, int error) {
    throw IoError(path, 0, "write failed: " + error_text(error));
}

// Writes all of bytes at offset of fd, retrying short writes; 0, or the errno of the failure.
int write_at(int fd, std::uint64_t offset, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t written = ::pwrite(fd, bytes.data(), bytes.size(), static_cast<off_t>(offset));
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) return written < 0 ? errno : EIO;
        bytes.remove_prefix(static_cast<std::size_t>(written));
        offset += static_cast<std::uint64_t>(written);
    }
    return 0;
}

// The folder a path's file lives in.
std::string folder_of(const std::string& path) {
    const std::string folder = std::filesystem::path(path).parent_path().string();
    return folder.empty() ? "." : folder;
}

// An unnamed file in path's folder (O_TMPFILE), or -1 where that is not supported.
int open_unnamed(const std::string& path) {
#ifdef O_TMPFILE
    // commit() names the file through /proc/self/fd; without /proc it could not.
    if (::access("/proc/self/fd", X_OK) != 0) return -1;
    return ::open(folder_of(path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
#else
    return -1;
#endif
}

// A name "<path>.peel-tmp-" plus six random letters and digits.
std::string random_tmp_name(const std::string& path) {
    static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    thread_local std::mt19937 rng{std::random_device{}()};
    std::string name = path + std::string(kTmpMarker);
    for (std::size_t i = 0; i < kTmpSuffix; ++i) name.push_back(kChars[rng() % (sizeof kChars - 1)]);
    return name;
}

// True when entry is a regular file named "<target>.peel-tmp-XXXXXX", ours, and stale.
bool is_stale_temporary(const std::filesystem::directory_entry& entry, const std::string& target) {
    const std::string name = entry.path().filename().string();
    if (name.size() != target.size() + kTmpMarker.size() + kTmpSuffix) return false;
    if (name.compare(0, target.size(), target) != 0) return false;
    if (name.compare(target.size(), kTmpMarker.size(), kTmpMarker) != 0) return false;
    struct stat info {};
    if (::lstat(entry.path().c_str(), &info) != 0 || !S_ISREG(info.st_mode) || info.st_uid != ::geteuid())
        return false;
    const auto modified = std::chrono::system_clock::from_time_t(info.st_mtime);
    return std::chrono::system_clock::now() - modified > kStaleAge;
}

// Removes temporaries of path that a killed process left behind (best effort).
void remove_stale_temporaries(const std::string& path) {
    const std::string target = std::filesystem::path(path).filename().string();
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder_of(path), ec))
        if (is_stale_temporary(entry, target)) ::unlink(entry.path().c_str());
}

// Symlinks followed before an output path is taken for a loop (the kernel's limit).
constexpr int kMaxLinks = 40;

// What an output path names once symlinks are followed.
struct Resolved {
    enum class Kind { replace, direct, descriptor };
    Kind kind = Kind::replace;
    std::string path;     // replace, direct: the symlinks' final target
    int descriptor = -1;  // descriptor: the open descriptor the path names
};

// The open descriptor a path names: "/dev/stdout", "/dev/fd/N", "/proc/self/fd/N" and the like.
std::optional<int> descriptor_named(std::string_view path) {
    if (path == "/dev/stdin") return 0;
    if (path == "/dev/stdout") return 1;
    if (path == "/dev/stderr") return 2;
    for (std::string_view prefix : {"/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/"}) {
        if (!path.starts_with(prefix)) continue;
        const std::string_view digits = path.substr(prefix.size());
        int fd = -1;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), fd);
        if (ec == std::errc() && end == digits.data() + digits.size() && fd >= 0) return fd;
    }
    return std::nullopt;
}

// The path a symlink points to, relative ones taken from the link's folder.
std::string link_target(const std::string& link) {
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::read_symlink(link, ec);
    if (ec) return link;  // gone in between: the open reports it
    if (target.is_absolute()) return target.string();
    return (std::filesystem::path(link).parent_path() / target).string();
}

// Follows the symlinks of an output path, opening nothing. Throws IoError
// for a folder and for a loop of links.
Resolved resolve(const std::string& path) {
    if (path == "-") return {Resolved::Kind::descriptor, path, STDOUT_FILENO};
    std::string at = path;
    for (int hops = 0;; ++hops) {
        if (const auto fd = descriptor_named(at)) return {Resolved::Kind::descriptor, at, *fd};
        struct stat info {};
        if (::lstat(at.c_str(), &info) != 0) return {Resolved::Kind::replace, at};  // a new file, or the open fails
        if (!S_ISLNK(info.st_mode)) break;
        if (hops == kMaxLinks) throw IoError(path, 0, "cannot create output: too many levels of symbolic links");
        at = link_target(at);
    }
    struct stat info {};
    if (::stat(at.c_str(), &info) != 0) return {Resolved::Kind::replace, at};
    if (S_ISDIR(info.st_mode)) throw IoError(path, 0, "cannot create output: it is a folder");
    if (S_ISREG(info.st_mode)) return {Resolved::Kind::replace, at};
    return {Resolved::Kind::direct, at};
}

// A descriptor of our own for a resolved direct output (a dup of a named
// descriptor, else the FIFO or device opened for writing). Throws IoError.
int open_direct_target(const Resolved& target, const std::string& path) {
    if (target.kind == Resolved::Kind::descriptor) {
        const int fd = ::fcntl(target.descriptor, F_DUPFD_CLOEXEC, 3);
        if (fd < 0) throw IoError(path, 0, "cannot write output: descriptor " + std::to_string(target.descriptor) +
                                               " is not open");
        return fd;
    }
    const int fd = ::open(target.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw IoError(path, 0, "cannot open output: " + error_text(errno));
    return fd;
}

// True when fsync means something for fd (a file or a block device, not a pipe or a terminal).
bool syncable(int fd) {
    struct stat info {};
    return ::fstat(fd, &info) == 0 && (S_ISREG(info.st_mode) || S_ISBLK(info.st_mode));
}

// The identity of a stat's file when the stat succeeded (status 0) on a regular file.
std::optional<FileId> regular_id(int status, const struct stat& info) {
    if (status != 0 || !S_ISREG(info.st_mode)) return std::nullopt;
    return FileId{static_cast<std::uint64_t>(info.st_dev), static_cast<std::uint64_t>(info.st_ino)};
}

// The identity of the regular file behind fd, if it is one.
std::optional<FileId> regular_id(int fd) {
    struct stat info {};
    return regular_id(::fstat(fd, &info), info);
}

// The identity of the regular file at path (links followed), if it is one.
std::optional<FileId> regular_id(const std::string& path) {
    struct stat info {};
    return regular_id(::stat(path.c_str(), &info), info);
}

// Gives a fresh temporary the mode (and, as root, the owner) of the file it
// replaces; a new output gets 0644 whatever the umask, to be read by others.
void take_over_attributes(int fd, const std::string& target) {
    struct stat info {};
    if (::stat(target.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) {
        (void)::fchmod(fd, 0644);
        return;
    }
    if (::geteuid() == 0) (void)::fchown(fd, info.st_uid, info.st_gid);
    (void)::fchmod(fd, info.st_mode & 07777);
}

}  // namespace

std::optional<FileId> input_file_id(const std::string& path) {
    return path == "-" ? regular_id(STDIN_FILENO) : regular_id(path);
}

std::optional<FileId> output_file_id(const std::string& path) {
    const Resolved target = resolve(path);
    if (target.kind == Resolved::Kind::descriptor) return regular_id(target.descriptor);
    return regular_id(target.path);
}

bool same_output(const std::string& a, const std::string& b) {
    const auto id_a = output_file_id(a), id_b = output_file_id(b);
    if (id_a || id_b) return id_a == id_b;
    const Resolved target_a = resolve(a), target_b = resolve(b);
    if (target_a.kind == Resolved::Kind::descriptor || target_b.kind == Resolved::Kind::descriptor)
        return target_a.kind == target_b.kind && target_a.descriptor == target_b.descriptor;
    std::error_code ec_a, ec_b;
    const auto path_a = std::filesystem::weakly_canonical(target_a.path, ec_a);
    const auto path_b = std::filesystem::weakly_canonical(target_b.path, ec_b);
    return !ec_a && !ec_b && path_a == path_b;
}

// A replaced output is probed by creating its (unnamed) temporary; a direct
// one only by checking that it could be opened for writing.
void check_output(const std::string& path) {
    const Resolved target = resolve(path);
    if (target.kind == Resolved::Kind::replace) {
        AtomicFile probe(path);
        return;
    }
    if (target.kind == Resolved::Kind::descriptor) {
        const int flags = ::fcntl(target.descriptor, F_GETFL);
        if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY)
            throw IoError(path, 0, "cannot write output: descriptor " + std::to_string(target.descriptor) +
                                       " is not open for writing");
        return;
    }
    if (::access(target.path.c_str(), W_OK) != 0) throw IoError(path, 0, "cannot open output: " + error_text(errno));
}

// Creates the temporary beside the target, or opens the direct output; nothing
// appears at a replaced target yet.
AtomicFile::AtomicFile(std::string path, bool rewrites, const std::string& spool_dir) : path_(std::move(path)) {
    const Resolved target = resolve(path_);
    if (target.kind == Resolved::Kind::replace) open_replacement(target.path);
    else open_direct(open_direct_target(target, path_), rewrites, spool_dir);
    std::setvbuf(file_, nullptr, _IONBF, 0);  // buffer_ is the only buffer
    buffer_.reserve(kBufferSize);
}

// The temporary that commit() renames onto target.
void AtomicFile::open_replacement(const std::string& target) {
    target_ = target;
    int fd = open_unnamed(target_);
    if (fd < 0) fd = open_named();
    take_over_attributes(fd, target_);
    file_ = ::fdopen(fd, "wb");
    if (file_ != nullptr) return;
    const int error = errno;
    ::close(fd);
    if (!tmp_path_.empty()) ::unlink(tmp_path_.c_str());
    throw IoError(path_, 0, "cannot create output: " + error_text(error));
}

// Writes go straight to fd, or to a spool copied to fd on commit.
void AtomicFile::open_direct(int fd, bool rewrites, const std::string& spool_dir) {
    direct_fd_ = fd;
    int written = fd;
    if (rewrites) {
        try {
            written = detail::open_scratch(detail::scratch_folder(spool_dir), path_);
        } catch (...) {
            ::close(direct_fd_);
            direct_fd_ = -1;
            throw;
        }
        spooled_ = true;
    }
    file_ = ::fdopen(written, spooled_ ? "w+b" : "wb");
    if (file_ != nullptr) return;
    const int error = errno;
    if (spooled_) ::close(written);
    ::close(direct_fd_);
    direct_fd_ = -1;
    throw IoError(path_, 0, "cannot write output: " + error_text(error));
}

// Creates the named temporary "<target>.peel-tmp-XXXXXX" (no O_TMPFILE here); returns its descriptor.
int AtomicFile::open_named() {
    tmp_path_ = target_ + std::string(kTmpMarker) + std::string(kTmpSuffix, 'X');
    const int fd = ::mkstemp(tmp_path_.data());
    if (fd >= 0) return fd;
    const int error = errno;
    tmp_path_.clear();
    throw IoError(path_, 0, "cannot create output: " + error_text(error));
}

// Gives the unnamed temporary a fresh "<path>.peel-tmp-XXXXXX" name.
void AtomicFile::link_temporary() {
    const std::string self = "/proc/self/fd/" + std::to_string(::fileno(file_));
    for (int attempt = 0; attempt < 100; ++attempt) {
        std::string name = random_tmp_name(target_);
        if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) {
            tmp_path_ = std::move(name);
            return;
        }
        if (errno != EEXIST) throw IoError(path_, 0, "cannot create output: " + error_text(errno));
    }
    throw IoError(path_, 0, "cannot create output: no free temporary name");
}

// Closes the temporary and removes it unless commit() renamed it (an
// unnamed one goes with its last descriptor); a direct output is just closed.
AtomicFile::~AtomicFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (spooled_ && direct_fd_ >= 0) ::close(direct_fd_);
    if (!committed_ && !tmp_path_.empty()) ::unlink(tmp_path_.c_str());
}

// Buffers bytes, handing them to the file once the buffer is full.
void AtomicFile::write(std::string_view bytes) {
    buffer_.append(bytes);
    size_ += bytes.size();
    if (buffer_.size() >= kBufferSize) flush_buffer();
}

// Shortest text that reads back as the same double.
void AtomicFile::write_number(double value) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    write(std::string_view(text, static_cast<std::size_t>(result.ptr - text)));
}

// Decimal digits of value.
void AtomicFile::write_number(unsigned long long value) {
    char text[24];
    const auto result = std::to_chars(text, text + sizeof text, value);
    write(std::string_view(text, static_cast<std::size_t>(result.ptr - text)));
}

// Hands the gathered bytes to the file; a short write is an error.
void AtomicFile::flush_buffer() {
    if (buffer_.empty()) return;
    if (file_ == nullptr) throw IoError(path_, 0, "write failed: output already closed");
    errno = 0;
    const std::size_t written = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
    if (written != buffer_.size()) throw_write_failed(path_, errno ? errno : EIO);
    buffer_.clear();
    start_writeback();
}

// Has the system start writing the file's bytes to disk every kWritebackChunk
// (without waiting): a large output is then mostly on disk by the time
// commit's fsync waits for it. Failures show up in that fsync.
void AtomicFile::start_writeback() {
#ifdef SYNC_FILE_RANGE_WRITE
    if (direct() || size_ - writeback_started_ < kWritebackChunk) return;
    ::sync_file_range(::fileno(file_), static_cast<off_t>(writeback_started_),
                      static_cast<off_t>(size_ - writeback_started_), SYNC_FILE_RANGE_WRITE);
    writeback_started_ = size_;
#endif
}

// Hands the buffer to the file, then writes bytes at offset (pwrite: the
// appending position stays at the end).
void AtomicFile::overwrite(std::uint64_t offset, std::string_view bytes) {
    if (offset > size_ || bytes.size() > size_ - offset)
        throw std::out_of_range("AtomicFile::overwrite: past the bytes written to " + path_);
    if (file_ == nullptr) throw IoError(path_, 0, "write failed: output already closed");
    if (direct() && !spooled_) throw std::logic_error("AtomicFile::overwrite: " + path_ + " was opened without rewrites");
    flush_buffer();
    if (const int error = write_at(::fileno(file_), offset, bytes)) throw_write_failed(path_, error);
}

// Flush, fsync, name an unnamed temporary, close (each checked), then
// rename onto the final path and clear away stale temporaries of it.
void AtomicFile::sync() {
    if (file_ == nullptr) throw IoError(path_, 0, "write failed: output already closed");
    flush_buffer();
    if (std::fflush(file_) != 0 || std::ferror(file_)) throw_write_failed(path_, errno ? errno : EIO);
    if (spooled_ || (direct() && !syncable(direct_fd_))) return;
    if (::fsync(::fileno(file_)) != 0) throw_write_failed(path_, errno);
}

void AtomicFile::commit() {
    if (committed_) return;
    if (direct()) return commit_direct();
    sync();
    if (tmp_path_.empty()) link_temporary();
    std::FILE* file = std::exchange(file_, nullptr);
    if (std::fclose(file) != 0) throw_write_failed(path_, errno);
    if (std::rename(tmp_path_.c_str(), target_.c_str()) != 0)
        throw IoError(path_, 0, "cannot replace output: " + error_text(errno));
    committed_ = true;
    remove_stale_temporaries(target_);
}

// Flushes (sync() fsyncs a written-through file or block device), or copies
// the spool through and syncs the output then; closes it (each checked). On a
// failure the destructor still closes what is open.
void AtomicFile::commit_direct() {
    sync();
    if (!spooled_) {
        committed_ = true;
        if (std::fclose(std::exchange(file_, nullptr)) != 0) throw_write_failed(path_, errno);
        return;
    }
    if (const int error = detail::copy_bytes(::fileno(file_), direct_fd_, size_)) throw_write_failed(path_, error);
    if (std::fclose(std::exchange(file_, nullptr)) != 0) throw_write_failed(path_, errno);
    if (syncable(direct_fd_) && ::fsync(direct_fd_) != 0 && errno != EINVAL) throw_write_failed(path_, errno);
    committed_ = true;
    if (::close(std::exchange(direct_fd_, -1)) != 0) throw_write_failed(path_, errno);
}

}  // namespace peel::io
