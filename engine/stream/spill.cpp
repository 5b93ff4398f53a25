// Unnamed spill files and the page store.
#include "engine/stream/spill.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <tbb/task_group.h>

namespace peel::detail::stream {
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
        std::memcpy(out, &p.xy.x, 8);
        std::memcpy(out + 8, &p.xy.y, 8);
        std::memcpy(out + 16, &p.id, 4);
        out += kRecordBytes;
    }
}

// Unpacks 20-byte records.
void unpack(const std::vector<char>& bytes, std::vector<SpilledPoint>& points) {
    points.resize(bytes.size() / kRecordBytes);
    const char* in = bytes.data();
    for (SpilledPoint& p : points) {
        std::memcpy(&p.xy.x, in, 8);
        std::memcpy(&p.xy.y, in + 8, 8);
        std::memcpy(&p.id, in + 16, 4);
        in += kRecordBytes;
    }
}

}  // namespace

SpillFile::SpillFile(const std::string& folder) : folder_(folder), fd_(open_unnamed(folder)) {}

SpillFile::~SpillFile() {
    if (fd_ >= 0) ::close(fd_);
}

std::uint64_t SpillFile::append(const void* data, std::size_t bytes) {
    const std::uint64_t at = claim(bytes);
    write_at(at, data, bytes);
    return at;
}

std::uint64_t SpillFile::claim(std::size_t bytes) {
    const std::uint64_t at = size_;
    size_ += bytes;
    return at;
}

void SpillFile::write_at(std::uint64_t offset, const void* data, std::size_t bytes) const {
    const char* p = static_cast<const char*>(data);
    for (std::size_t done = 0; done < bytes;) {
        const ssize_t n = ::pwrite(fd_, p + done, bytes - done, static_cast<off_t>(offset + done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(folder_, "write failed after " + std::to_string(offset + done) + " bytes");
        done += static_cast<std::size_t>(n);
    }
}

void SpillFile::discard(std::uint64_t offset, std::size_t bytes) {
#ifdef FALLOC_FL_PUNCH_HOLE
    ::fallocate(fd_, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, static_cast<off_t>(offset), static_cast<off_t>(bytes));
#else
    (void)offset, (void)bytes;
#endif
}

// Writes packed pages in background tasks, a bounded number at a time.
class PageStore::Writer {
public:
    explicit Writer(const SpillFile& file) : file_(file) {}
    ~Writer() {
        try {
            tasks_.wait();
        } catch (...) {  // an unwinding caller has its own error; the files go with the store
        }
    }

    // Writes the page at offset in a task; first throws an earlier write's failure.
    void write(std::uint64_t offset, std::vector<char> page) {
        if (failed_ || in_flight_ >= kMaxInFlight) wait();
        ++in_flight_;
        tasks_.run([this, offset, page = std::move(page)] {
            try {
                file_.write_at(offset, page.data(), page.size());
            } catch (...) {
                failed_ = true;
                --in_flight_;
                throw;  // task_group::wait rethrows it
            }
            --in_flight_;
        });
    }
    // Waits for every write; throws the first failure.
    void wait() { tasks_.wait(); }

private:
    static constexpr int kMaxInFlight = 32;  // pages (at most 80 KiB each) handed over and not yet written
    const SpillFile& file_;
    tbb::task_group tasks_;
    std::atomic<int> in_flight_{0};
    std::atomic<bool> failed_{false};
};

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
    : file_(folder), writer_(std::make_unique<Writer>(file_)),
      page_points_(std::clamp(buffer_bytes / std::max<std::size_t>(1, lists) / sizeof(SpilledPoint), kPagePointsMin,
                              kPagePointsMax)),
      buffers_(lists), pages_(lists), counts_(lists, 0) {}

PageStore::~PageStore() = default;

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
    const std::uint64_t at = file_.claim(bytes.size());
    pages_[k].push_back(at);
    writer_->write(at, std::move(bytes));
    buffers_[k].clear();
}

void PageStore::flush() {
    for (std::size_t k = 0; k < buffers_.size(); ++k) {
        if (!buffers_[k].empty()) write_page(k);
        std::vector<SpilledPoint>().swap(buffers_[k]);
    }
    writer_->wait();
}

void PageStore::discard(std::size_t k) {
    for (std::size_t page = 0; page < pages_[k].size(); ++page)
        file_.discard(pages_[k][page], static_cast<std::size_t>(count(k, page, page + 1)) * kRecordBytes);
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

}  // namespace peel::detail::stream
