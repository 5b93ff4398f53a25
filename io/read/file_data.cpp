// FileData: mmap for regular files, read(2) to the end for anything else.
#include "read/file_data.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "peel/io/error.hpp"

namespace peel::io::detail {
namespace {

// Builds the "cannot open" error for a path and an errno value.
IoError open_error(const std::string& path, int error) {
    return IoError(path, 0, std::string("cannot open: ") + std::strerror(error));
}

// An open read-only file descriptor, closed on scope exit.
class FileHandle {
public:
    explicit FileHandle(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        if (fd_ < 0) throw open_error(path, errno);
    }
    ~FileHandle() { ::close(fd_); }
    FileHandle(const FileHandle&) = delete;
    FileHandle& operator=(const FileHandle&) = delete;

    int fd() const { return fd_; }

private:
    int fd_;
};

// Reads everything left in a descriptor (pipes, or where mmap fails).
std::string read_all(int fd, const std::string& path) {
    std::string data;
    std::size_t used = 0;
    for (;;) {
        if (data.size() - used < 65536) data.resize(std::max<std::size_t>(2 * data.size(), 65536));
        const ssize_t got = ::read(fd, data.data() + used, data.size() - used);
        if (got == 0) break;
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw IoError(path, 0, std::string("cannot read: ") + std::strerror(errno));
        used += static_cast<std::size_t>(got);
    }
    data.resize(used);
    return data;
}

// Asks for transparent huge pages under the whole 2 MiB pages of a buffer.
void advise_huge_pages([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
    const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

}  // namespace

// Reserves, advises, then sizes (the zeroing touches huge pages).
std::vector<Point> point_buffer(std::size_t n) {
    std::vector<Point> points;
    points.reserve(n);
    advise_huge_pages(points.data(), n * sizeof(Point));
    points.resize(n);
    return points;
}

// Maps a non-empty regular file whole; reads other kinds (and unmappable files).
FileData::FileData(const std::string& path) {
    const FileHandle file(path);
    struct stat info {};
    if (::fstat(file.fd(), &info) != 0) throw open_error(path, errno);
    if (S_ISDIR(info.st_mode)) throw open_error(path, EISDIR);
    if (S_ISREG(info.st_mode) && info.st_size > 0) {
        const auto size = static_cast<std::size_t>(info.st_size);
        void* addr = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, file.fd(), 0);
        if (addr != MAP_FAILED) {
            ::madvise(addr, size, MADV_SEQUENTIAL);
            map_ = addr;
            map_size_ = size;
            view_ = {static_cast<const char*>(addr), size};
            return;
        }
    }
    copy_ = read_all(file.fd(), path);
    view_ = copy_;
}

// Unmaps the file, if it was mapped.
FileData::~FileData() {
    if (map_ != nullptr) ::munmap(map_, map_size_);
}

}  // namespace peel::io::detail
