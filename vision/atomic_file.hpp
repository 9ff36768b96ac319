// Atomic, durable file replacement: write FILE.tmp, fsync, keep the old FILE as FILE.prev, rename, fsync the folder.
#pragma once
#include <string>

namespace gd::vision {

// Returns "" on success, else "<path>: <reason>"; on failure FILE is as it was.
std::string write_file_atomically(const std::string& path, const std::string& text);

// "fnv1a64:<16 hex digits>" of the text: the checksum the project's versioned files carry.
std::string fnv1a64_checksum(const std::string& text);

}  // namespace gd::vision
