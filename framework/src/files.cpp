#include "lida/files.hpp"

namespace lida {

std::string describe_file_type(std::filesystem::file_type type) {
  using T = std::filesystem::file_type;
  switch (type) {
    case T::regular: return "a regular file";
    case T::directory: return "a directory";
    case T::character: return "a character device";
    case T::block: return "a block device";
    case T::fifo: return "a FIFO";
    case T::socket: return "a socket";
    case T::symlink: return "a symbolic link";
    case T::not_found: return "nothing";
    default: return "an unknown kind of file";
  }
}

}  // namespace lida
