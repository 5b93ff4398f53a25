// Unnamed spill files and the page store.
#include "engine/stream/spill.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace peel::stream {
namespace {

// Points per page: at most 4096 points of 20 bytes (80 KiB), at least 64.
constexpr std::size_t kPagePointsMax = 4096, kPagePointsMin = 64;
constexpr std::size_t kRecordBytes = sizeof(double) * 2 + sizeof(PointId);

// Throws the error of a spill file operation, with errno's text.
[[noreturn]] void fail(const std::string& folder, const std::string& what) {
    throw std::runtime_error("spill file in " + folder + ": " + what + ": " + std::strerror(errno));
}

// Opens an unnamed file in folder: O_TMPFILE, else mkstemp and unlink.
int open_unnamed(const std::string& folder) {
#ifdef O_TMPFILE
    const int fd = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd >= 0) return fd;
#endif
    std::string name = folder + "/peel-spill-XXXXXX";
    const int named = ::mkstemp(name.data());
    if (named < 0) fail(folder, "cannot create");
    ::unlink(name.c_str());
    return named;
}

// Packs points into 20-byte records.
void pack(std::span<const SpilledPoint> points, std::vector<char>& bytes) {
    bytes.resize(points.size() * kRecordBytes);
    char* out = bytes.data();
    for (const SpilledPoint& p : points) {
        std::memcpy(out, &p.xy.x, 8), std::memcpy(out + 8, &p.xy.y, 8), std::memcpy(out + 16, &p.id, 4);
        out += kRecordBytes;
    }
}

// Unpacks 20-byte records.
void unpack(const std::vector<char>& bytes, std::vector<SpilledPoint>& points) {
    points.resize(bytes.size() / kRecordBytes);
    const char* in = bytes.data();
    for (SpilledPoint& p : points) {
        std::memcpy(&p.xy.x, in, 8), std::memcpy(&p.xy.y, in + 8, 8), std::memcpy(&p.id, in + 16, 4);
        in += kRecordBytes;
    }
}

}  // namespace

SpillFile::SpillFile(const std::string& folder) : folder_(folder), fd_(open_unnamed(folder)) {}

SpillFile::~SpillFile() {
    if (fd_ >= 0) ::close(fd_);
}

std::uint64_t SpillFile::append(const void* data, std::size_t bytes) {
    const std::uint64_t at = size_;
    const char* p = static_cast<const char*>(data);
    for (std::size_t done = 0; done < bytes;) {
        const ssize_t n = ::pwrite(fd_, p + done, bytes - done, static_cast<off_t>(size_ + done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(folder_, "write failed after " + std::to_string(size_ + done) + " bytes");
        done += static_cast<std::size_t>(n);
    }
    size_ += bytes;
    return at;
}

void SpillFile::read(std::uint64_t offset, void* out, std::size_t bytes) const {
    char* p = static_cast<char*>(out);
    for (std::size_t done = 0; done < bytes;) {
        const ssize_t n = ::pread(fd_, p + done, bytes - done, static_cast<off_t>(offset + done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(folder_, "short read at offset " + std::to_string(offset + done));
        done += static_cast<std::size_t>(n);
    }
}

PageStore::PageStore(const std::string& folder, std::size_t lists, std::size_t buffer_bytes)
    : file_(folder),
      page_points_(std::clamp(buffer_bytes / std::max<std::size_t>(1, lists) / sizeof(SpilledPoint), kPagePointsMin,
                              kPagePointsMax)),
      buffers_(lists), pages_(lists), counts_(lists, 0) {}

void PageStore::add(std::size_t k, const SpilledPoint& p) {
    std::vector<SpilledPoint>& buffer = buffers_[k];
    if (buffer.capacity() == 0) buffer.reserve(page_points_);
    buffer.push_back(p);
    ++counts_[k];
    if (buffer.size() == page_points_) write_page(k);
}

void PageStore::write_page(std::size_t k) {
    std::vector<char> bytes;
    pack(buffers_[k], bytes);
    pages_[k].push_back(file_.append(bytes.data(), bytes.size()));
    buffers_[k].clear();
}

void PageStore::flush() {
    for (std::size_t k = 0; k < buffers_.size(); ++k) {
        if (!buffers_[k].empty()) write_page(k);
        std::vector<SpilledPoint>().swap(buffers_[k]);
    }
}

std::uint64_t PageStore::count(std::size_t k, std::size_t first, std::size_t last) const {
    const std::uint64_t begin = std::min<std::uint64_t>(counts_[k], std::uint64_t{first} * page_points_);
    return std::min<std::uint64_t>(counts_[k], std::uint64_t{last} * page_points_) - begin;
}

void PageStore::read(std::size_t k, std::size_t first, std::size_t last,
                     const std::function<void(std::span<const SpilledPoint>)>& visit) const {
    std::vector<char> bytes;
    std::vector<SpilledPoint> points;
    for (std::size_t page = first; page < last; ++page) {
        bytes.resize(static_cast<std::size_t>(count(k, page, page + 1)) * kRecordBytes);
        file_.read(pages_[k][page], bytes.data(), bytes.size());
        unpack(bytes, points);
        visit(points);
    }
}

}  // namespace peel::stream
