// The errors peel throws on bad input or options: one family under
// peel::Error, each carrying the data its message names.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace peel {

// Anything peel refuses to run on; what() is ready to print.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A file that cannot be read or written, or holds bad data. what() reads
// "file:line: message" (or "file: message" when line is 0). io::IoError is one.
class FileError : public Error {
public:
    FileError(std::string file, std::size_t line, const std::string& message)
        : Error(format(file, line, message)), file_(std::move(file)), line_(line) {}

    const std::string& file() const { return file_; }
    std::size_t line() const { return line_; }  // 1-based line or record; 0 when not tied to one

private:
    // The message with the file and line in front.
    static std::string format(const std::string& file, std::size_t line, const std::string& message) {
        return line ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
    }
    std::string file_;
    std::size_t line_;
};

// The most points one run takes: every id, and one past the last, fit in 32 bits.
constexpr std::size_t kMaxPoints = std::size_t{0xffffffffu} - 1;

// More points than 32-bit ids can name.
class TooManyPoints : public Error {
public:
    TooManyPoints(std::size_t count, std::size_t limit)
        : Error("too many points for 32-bit ids: " + std::to_string(count) + ", at most " + std::to_string(limit)),
          count_(count),
          limit_(limit) {}

    std::size_t count() const { return count_; }
    std::size_t limit() const { return limit_; }

private:
    std::size_t count_;
    std::size_t limit_;
};

// Throws TooManyPoints when count points are more than kMaxPoints.
inline void check_point_count(std::size_t count) {
    if (count > kMaxPoints) throw TooManyPoints(count, kMaxPoints);
}

// An option value peel cannot take: the option's name, the value as text,
// and why. what() reads "name = value: why" unless the message is given whole
// (the CLI's wording, which names the flag its own way).
class InvalidOption : public Error {
public:
    InvalidOption(std::string name, std::string value, std::string why)
        : InvalidOption(name, value, why, name + " = " + value + ": " + why) {}
    InvalidOption(std::string name, std::string value, std::string why, const std::string& message)
        : Error(message), name_(std::move(name)), value_(std::move(value)), why_(std::move(why)) {}

    const std::string& name() const { return name_; }    // empty where no one option is at fault
    const std::string& value() const { return value_; }  // empty where no one value is at fault
    const std::string& why() const { return why_; }

private:
    std::string name_;
    std::string value_;
    std::string why_;
};

}  // namespace peel
