// Errors raised by readers and writers; they carry the file and line.
#pragma once

#include "peel/errors.hpp"

namespace peel::io {

// An input or output failure: a peel::FileError, whose what() reads
// "file:line: message" (or "file: message" when line is 0), ready to print.
class IoError : public FileError {
public:
    using FileError::FileError;
};

}  // namespace peel::io
