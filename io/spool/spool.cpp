// Unnamed scratch files and the copies into and out of them.
#include "spool/spool.hpp"

#include <fcntl.h>
#include <sys/sendfile.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <system_error>

#include "peel/io/error.hpp"

namespace peel::io::detail {

namespace {

// Bytes handed to sendfile at a time.
constexpr std::size_t kSendChunk = std::size_t{1} << 30;

// Bytes a read and write copy moves at a time.
constexpr std::size_t kCopyChunk = std::size_t{1} << 16;

// Writes all of bytes to fd, retrying short writes; 0 or the errno of the failure.
int write_all(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t put = ::write(fd, bytes.data(), bytes.size());
        if (put < 0 && errno == EINTR) continue;
        if (put <= 0) return put < 0 ? errno : EIO;
        bytes.remove_prefix(static_cast<std::size_t>(put));
    }
    return 0;
}

}  // namespace

std::string scratch_folder(const std::string& dir) {
    if (!dir.empty()) return dir;
    const char* tmp = std::getenv("TMPDIR");
    return tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
}

int open_scratch(const std::string& folder, const std::string& what_for) {
#ifdef O_TMPFILE
    if (const int fd = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600); fd >= 0) return fd;
#endif
    std::string name = folder + "/peel-scratch-XXXXXX";
    const int fd = ::mkstemp(name.data());
    if (fd < 0)
        throw IoError(what_for, 0, "cannot create a scratch file in " + folder + ": " +
                                       std::generic_category().message(errno));
    ::unlink(name.c_str());
    return fd;
}

// sendfile while the output takes it, then pread and write.
int copy_bytes(int from, int to, unsigned long long size) {
    off_t offset = 0;
    const auto left = [&] { return size - static_cast<std::uint64_t>(offset); };
    while (left() > 0) {
        const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(left(), kSendChunk));
        const ssize_t sent = ::sendfile(to, from, &offset, want);
        if (sent < 0 && errno == EINTR) continue;
        if (sent < 0 && (errno == EINVAL || errno == ENOSYS)) break;
        if (sent <= 0) return sent < 0 ? errno : EIO;
    }
    std::array<char, kCopyChunk> chunk{};
    while (left() > 0) {
        const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(left(), chunk.size()));
        const ssize_t got = ::pread(from, chunk.data(), want, offset);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) return got < 0 ? errno : EIO;
        if (const int error = write_all(to, std::string_view(chunk.data(), static_cast<std::size_t>(got))))
            return error;
        offset += got;
    }
    return 0;
}

int copy_until_end(int from, int to) {
    std::array<char, kCopyChunk> chunk{};
    for (;;) {
        const ssize_t got = ::read(from, chunk.data(), chunk.size());
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) return errno;
        if (got == 0) return 0;
        if (const int error = write_all(to, std::string_view(chunk.data(), static_cast<std::size_t>(got))))
            return error;
    }
}

}  // namespace peel::io::detail
