// Errors raised by readers and writers; they carry the file and line.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace peel::io {

// An input or output failure. what() reads "file:line: message" (or
// "file: message" when line is 0), ready to print.
class IoError : public std::runtime_error {
public:
    IoError(std::string file, std::size_t line, const std::string& message)
        : std::runtime_error(format(file, line, message)), file_(std::move(file)), line_(line) {}

    const std::string& file() const { return file_; }
    std::size_t line() const { return line_; }  // 1-based; 0 when not tied to a line

private:
    static std::string format(const std::string& file, std::size_t line, const std::string& message) {
        return line ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
    }
    std::string file_;
    std::size_t line_;
};

}  // namespace peel::io
