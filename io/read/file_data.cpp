// FileData: the whole file through read(2) (large files in parallel pieces), into an uninitialised buffer sized from fstat.
#include "read/file_data.hpp"

#include <fcntl.h>
#include <sys/mman.h>  // madvise
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

#include <tbb/parallel_for.h>

#include "peel/io/error.hpp"
#include "peel/io/read_points.hpp"
#include "spool/spool.hpp"

namespace peel::io::detail {
namespace {


// Asks for transparent huge pages under the whole 2 MiB pages of a buffer.
void advise_huge_pages([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
    const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

// Builds the "cannot open" error for a path and an errno value.
IoError open_error(const std::string& path, int error) {
    return IoError(path, 0, std::string("cannot open: ") + std::strerror(error));
}

// The descriptor standard input is read from once it was set aside, else -1.
int& standard_input_file() {
    static int fd = -1;
    return fd;
}

}  // namespace

std::uint64_t regular_file_size(const std::string& path) {
    struct stat info {};
    const int standard_input = path == kStandardInputName ? standard_input_file() : -1;
    const int status = standard_input >= 0 ? ::fstat(standard_input, &info) : ::stat(path.c_str(), &info);
    if (status != 0 || !S_ISREG(info.st_mode)) return 0;
    return static_cast<std::uint64_t>(info.st_size);
}

// Opens path read-only, or duplicates the set-aside standard input.
static int open_input(const std::string& path) {
    if (path == kStandardInputName && standard_input_file() >= 0)
        return ::fcntl(standard_input_file(), F_DUPFD_CLOEXEC, 3);
    return ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
}

FileHandle::FileHandle(const std::string& path) : path_(path), fd_(open_input(path)) {
    if (fd_ < 0) throw open_error(path, errno);
}

FileHandle::~FileHandle() { ::close(fd_); }

std::size_t FileHandle::read_at(std::uint64_t offset, char* out, std::size_t bytes) const {
    std::size_t done = 0;
    while (done < bytes) {
        const ssize_t n = ::pread(fd_, out + done, bytes - done, static_cast<off_t>(offset + done));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw IoError(path_, 0, std::string("read failed: ") + std::strerror(errno));
        if (n == 0) break;
        done += static_cast<std::size_t>(n);
    }
    return done;
}

// Reserves, advises, then sizes (the zeroing touches huge pages).
std::vector<Point> point_buffer(std::size_t n) {
    std::vector<Point> points;
    points.reserve(n);
    advise_huge_pages(points.data(), n * sizeof(Point));
    points.resize(n);
    return points;
}

// Reads to the end of the file: sized from fstat, grown when the file grows or is a pipe.
FileData::FileData(const std::string& path) {
    const FileHandle file(path);
    struct stat info {};
    if (::fstat(file.fd(), &info) != 0) throw open_error(path, errno);
    if (S_ISDIR(info.st_mode)) throw open_error(path, EISDIR);
    const std::size_t expected = S_ISREG(info.st_mode) ? static_cast<std::size_t>(info.st_size) : 0;
    grow(expected + 1);  // one spare byte: reaching it means the file grew
    size_ = read_in_parallel(file, expected);  // pread leaves the file offset where it was
    // A regular file reads on from there, whatever its offset (the set-aside standard input shares one).
    if (S_ISREG(info.st_mode) && ::lseek(file.fd(), static_cast<off_t>(size_), SEEK_SET) < 0)
        throw IoError(path, 0, std::string("cannot read: ") + std::strerror(errno));
    for (;;) {
        if (size_ == capacity_) grow(2 * capacity_);
        const ssize_t got = ::read(file.fd(), data_.get() + size_, capacity_ - size_);
        if (got == 0) break;
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw IoError(path, 0, std::string("cannot read: ") + std::strerror(errno));
        size_ += static_cast<std::size_t>(got);
    }
}

// Reads the first `bytes` of a large file in pieces on all threads (each
// thread's copy also faults in its part of the fresh buffer); returns how
// many came before the first piece that ended early (a file cut meanwhile).
std::size_t FileData::read_in_parallel(const FileHandle& file, std::size_t bytes) {
    constexpr std::size_t kPiece = std::size_t{8} << 20;
    if (bytes < 2 * kPiece) return 0;
    std::vector<std::size_t> got((bytes + kPiece - 1) / kPiece);
    tbb::parallel_for(std::size_t{0}, got.size(), [&](std::size_t k) {
        const std::size_t begin = k * kPiece, n = std::min(kPiece, bytes - begin);
        got[k] = file.read_at(begin, data_.get() + begin, n);
    });
    std::size_t size = 0;
    for (std::size_t k = 0; k < got.size(); ++k) {
        size += got[k];
        if (got[k] < std::min(kPiece, bytes - k * kPiece)) break;
    }
    return size;
}

void FileData::grow(std::size_t capacity) {
    capacity = std::max<std::size_t>(capacity, 65536);
    auto bigger = std::make_unique_for_overwrite<char[]>(capacity);
    advise_huge_pages(bigger.get(), capacity);
    if (size_ > 0) std::memcpy(bigger.get(), data_.get(), size_);
    data_ = std::move(bigger);
    capacity_ = capacity;
}

}  // namespace peel::io::detail

namespace peel::io {

// A regular file read from its start is read where it is; anything else is copied aside first.
void set_aside_standard_input(const std::string& scratch_dir) {
    int& file = detail::standard_input_file();
    if (file >= 0) return;
    const std::string name(kStandardInputName);
    struct stat info {};
    if (::fstat(STDIN_FILENO, &info) != 0) throw IoError(name, 0, "cannot read: standard input is not open");
    if (S_ISREG(info.st_mode) && ::lseek(STDIN_FILENO, 0, SEEK_CUR) == 0) {
        file = ::fcntl(STDIN_FILENO, F_DUPFD_CLOEXEC, 3);
        return;
    }
    const int scratch = detail::open_scratch(detail::scratch_folder(scratch_dir), name);
    if (const int error = detail::copy_until_end(STDIN_FILENO, scratch)) {
        ::close(scratch);
        throw IoError(name, 0, "cannot set standard input aside: " + std::string(std::strerror(error)));
    }
    file = scratch;
}

}  // namespace peel::io
