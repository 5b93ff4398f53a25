// Unnamed scratch files: standard input copied aside to be read like a file,
// and direct outputs whose header is written last.
#pragma once

#include <string>

namespace peel::io::detail {

// The folder scratch files go to: dir, else TMPDIR, else /tmp.
std::string scratch_folder(const std::string& dir);

// An unnamed read-write file in folder (O_TMPFILE, else a named one removed
// at once), gone with its last descriptor. Throws IoError naming what_for.
int open_scratch(const std::string& folder, const std::string& what_for);

// Copies size bytes of from, from its start, to the end of to; 0 or the errno of the failure.
int copy_bytes(int from, int to, unsigned long long size);

// Copies everything readable from from (a pipe, a terminal) to to; 0 or the errno of the failure.
int copy_until_end(int from, int to);

}  // namespace peel::io::detail
