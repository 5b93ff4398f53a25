// Spill storage of the streaming path: unnamed files in the temporary folder,
// points kept per block in fixed-size pages.
#pragma once

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "peel/types.hpp"

namespace peel::detail::stream {

// A read-write file with no name in folder (O_TMPFILE, else a name unlinked at
// once): the system removes it when it is closed, even after a kill.
class SpillFile {
public:
    explicit SpillFile(const std::string& folder);  // throws std::runtime_error naming the folder
    ~SpillFile();
    SpillFile(const SpillFile&) = delete;
    SpillFile& operator=(const SpillFile&) = delete;

    // Appends bytes at the end; returns their offset. Throws on a short write (disk full).
    std::uint64_t append(const void* data, std::size_t bytes);
    // Claims `bytes` at the end for a later write_at; returns their offset.
    std::uint64_t claim(std::size_t bytes);
    // Writes bytes at offset (a claimed range; several threads may write at once). Throws on a short write.
    void write_at(std::uint64_t offset, const void* data, std::size_t bytes) const;
    // Gives the storage of bytes at offset back, where the file system can (they read as zeros after).
    void discard(std::uint64_t offset, std::size_t bytes);
    // Reads bytes at offset into out. Throws on a short read.
    void read(std::uint64_t offset, void* out, std::size_t bytes) const;
    std::uint64_t size() const { return size_; }

private:
    std::string folder_;
    int fd_ = -1;
    std::uint64_t size_ = 0;
};

// A point and its input id, as spilled.
struct SpilledPoint {
    Point xy;
    PointId id;
};

// Points appended per list (a block's own points, its halo), buffered in
// memory a page at a time and read back list by list in append order. Full
// pages are written by a background task while the caller goes on adding
// (on two cores, copying into the page cache was a third of the spill pass).
class PageStore {
public:
    // Page buffers take at most about buffer_bytes together (pages of 64 to 4096 points).
    PageStore(const std::string& folder, std::size_t lists, std::size_t buffer_bytes);
    ~PageStore();

    // Appends a point to list k.
    void add(std::size_t k, const SpilledPoint& p);
    // Writes out the partly filled pages and waits for every write; call once,
    // after the last add. Throws the first write's failure (also from add).
    void flush();
    // Points in list k.
    std::uint64_t count(std::size_t k) const { return counts_[k]; }
    // Pages in list k (after flush).
    std::size_t pages(std::size_t k) const { return pages_[k].size(); }
    // Points in pages [first, last) of list k.
    std::uint64_t count(std::size_t k, std::size_t first, std::size_t last) const;
    // Calls visit with the points of pages [first, last) of list k, a page at
    // a time, in append order (several threads may read at once).
    void read(std::size_t k, std::size_t first, std::size_t last,
              const std::function<void(std::span<const SpilledPoint>)>& visit) const;
    std::uint64_t bytes() const { return file_.size(); }
    // Gives the pages of list k back to the system: it is not read again. Its
    // page-cache pages are then reused by the next writes, which on virtual
    // machines costs a tenth of filling pages the system has not handed out lately.
    void discard(std::size_t k);

private:
    class Writer;

    // Hands the buffer of list k to the writer as a page.
    void write_page(std::size_t k);

    SpillFile file_;
    std::unique_ptr<Writer> writer_;
    std::size_t page_points_;
    std::vector<std::vector<SpilledPoint>> buffers_;
    std::vector<std::vector<std::uint64_t>> pages_;  // per list: page offsets (full pages but maybe the last)
    std::vector<std::uint64_t> counts_;
};

// Records appended per list, a page of them buffered per list, and read back
// list by list in append order; the pages go to one spill file.
template <class T>
class RecordLists {
public:
    RecordLists(const std::string& folder, std::size_t lists, std::size_t page_records)
        : file_(folder), page_(std::max<std::size_t>(1, page_records)), buffers_(lists), pages_(lists) {}

    // Appends r to list k. Throws on a short write (disk full).
    void add(std::size_t k, const T& r) {
        std::vector<T>& buffer = buffers_[k];
        buffer.push_back(r);
        if (buffer.size() == page_) {
            pages_[k].push_back(file_.append(buffer.data(), buffer.size() * sizeof(T)));
            buffer.clear();
        }
    }
    // The records of list k, in append order.
    std::vector<T> read(std::size_t k) const {
        std::vector<T> out(pages_[k].size() * page_ + buffers_[k].size());
        for (std::size_t p = 0; p < pages_[k].size(); ++p)
            file_.read(pages_[k][p], out.data() + p * page_, page_ * sizeof(T));
        std::copy(buffers_[k].begin(), buffers_[k].end(), out.begin() + static_cast<std::ptrdiff_t>(pages_[k].size() * page_));
        return out;
    }
    std::size_t lists() const { return buffers_.size(); }
    std::uint64_t bytes() const { return file_.size(); }

private:
    SpillFile file_;
    std::size_t page_;
    std::vector<std::vector<T>> buffers_;
    std::vector<std::vector<std::uint64_t>> pages_;
};

}  // namespace peel::detail::stream
