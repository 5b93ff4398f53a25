// AtomicFile: buffered writes to a temporary beside the target, renamed on commit.
#include "peel/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "peel/io/error.hpp"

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

}  // namespace

// Creates the temporary in path's folder; nothing appears at path itself yet.
AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    int fd = open_unnamed(path_);
    if (fd < 0) fd = open_named();
    (void)::fchmod(fd, 0644);  // outputs are meant to be read by others, whatever the umask
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
        const int error = errno;
        ::close(fd);
        if (!tmp_path_.empty()) ::unlink(tmp_path_.c_str());
        throw IoError(path_, 0, "cannot create output: " + error_text(error));
    }
    std::setvbuf(file_, nullptr, _IONBF, 0);  // buffer_ is the only buffer
    buffer_.reserve(kBufferSize);
}

// Creates the named temporary "<path>.peel-tmp-XXXXXX" (no O_TMPFILE here); returns its descriptor.
int AtomicFile::open_named() {
    tmp_path_ = path_ + std::string(kTmpMarker) + std::string(kTmpSuffix, 'X');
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
        std::string name = random_tmp_name(path_);
        if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) {
            tmp_path_ = std::move(name);
            return;
        }
        if (errno != EEXIST) throw IoError(path_, 0, "cannot create output: " + error_text(errno));
    }
    throw IoError(path_, 0, "cannot create output: no free temporary name");
}

// Closes the temporary and removes it unless commit() renamed it (an
// unnamed one goes with its last descriptor).
AtomicFile::~AtomicFile() {
    if (file_ != nullptr) std::fclose(file_);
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
    if (size_ - writeback_started_ < kWritebackChunk) return;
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
    flush_buffer();
    if (const int error = write_at(::fileno(file_), offset, bytes)) throw_write_failed(path_, error);
}

// Flush, fsync, name an unnamed temporary, close (each checked), then
// rename onto the final path and clear away stale temporaries of it.
void AtomicFile::sync() {
    if (file_ == nullptr) throw IoError(path_, 0, "write failed: output already closed");
    flush_buffer();
    if (std::fflush(file_) != 0 || std::ferror(file_)) throw_write_failed(path_, errno ? errno : EIO);
    if (::fsync(::fileno(file_)) != 0) throw_write_failed(path_, errno);
}

void AtomicFile::commit() {
    if (committed_) return;
    sync();
    if (tmp_path_.empty()) link_temporary();
    std::FILE* file = std::exchange(file_, nullptr);
    if (std::fclose(file) != 0) throw_write_failed(path_, errno);
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
        throw IoError(path_, 0, "cannot replace output: " + error_text(errno));
    committed_ = true;
    remove_stale_temporaries(path_);
}

}  // namespace peel::io
