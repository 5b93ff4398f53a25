// AtomicFile: buffered writes to a temporary beside the target, renamed on commit.
#include "peel/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <system_error>
#include <utility>

#include "peel/io/error.hpp"

namespace peel::io {

namespace {

// Bytes gathered before one fwrite.
constexpr std::size_t kBufferSize = std::size_t{1} << 20;

// The text of an errno value.
std::string error_text(int error) { return std::generic_category().message(error); }

// Raises the error every failed write, flush, sync or close reports.
[[noreturn]] void throw_write_failed(const std::string& path, int error) {
    throw IoError(path, 0, "write failed: " + error_text(error));
}

}  // namespace

// Creates the temporary beside path; nothing appears at path itself yet.
AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), tmp_path_(path_ + ".peel-tmp-XXXXXX") {
    const int fd = ::mkstemp(tmp_path_.data());
    if (fd < 0) throw IoError(path_, 0, "cannot create output: " + error_text(errno));
    (void)::fchmod(fd, 0644);  // mkstemp creates 0600; outputs are meant to be read by others
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
        const int error = errno;
        ::close(fd);
        ::unlink(tmp_path_.c_str());
        throw IoError(path_, 0, "cannot create output: " + error_text(error));
    }
    std::setvbuf(file_, nullptr, _IONBF, 0);  // buffer_ is the only buffer
    buffer_.reserve(kBufferSize);
}

// Closes the temporary and removes it unless commit() renamed it.
AtomicFile::~AtomicFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (!committed_) ::unlink(tmp_path_.c_str());
}

// Buffers bytes, handing them to the file once the buffer is full.
void AtomicFile::write(std::string_view bytes) {
    buffer_.append(bytes);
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
}

// Flush, fsync, close (each checked), then rename onto the final path.
void AtomicFile::commit() {
    if (committed_) return;
    if (file_ == nullptr) throw IoError(path_, 0, "write failed: output already closed");
    flush_buffer();
    if (std::fflush(file_) != 0 || std::ferror(file_)) throw_write_failed(path_, errno ? errno : EIO);
    if (::fsync(::fileno(file_)) != 0) throw_write_failed(path_, errno);
    std::FILE* file = std::exchange(file_, nullptr);
    if (std::fclose(file) != 0) throw_write_failed(path_, errno);
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
        throw IoError(path_, 0, "cannot replace output: " + error_text(errno));
    committed_ = true;
}

}  // namespace peel::io
