#pragma once

// What is at a path, in words, for errors that refuse a path that is not the file they expected.

#include <filesystem>
#include <string>

namespace lida {

// "a directory", "a character device", "a block device", "a FIFO", "a socket", "a regular file",
// "nothing" (no such path) or "an unknown kind of file".
std::string describe_file_type(std::filesystem::file_type type);

}  // namespace lida
