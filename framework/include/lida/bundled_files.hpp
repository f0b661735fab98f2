#pragma once

// Where the files lida ships with it are at run time (the configs, the youBot's URDF, the plot
// scripts): under <prefix>/share/lida for an installed lida (cmake --install, the Debian
// package's /usr), in the source tree for a build tree. Both are told from where the framework
// library (liblida.so) that this process loaded lies, so the lida command, the Python package
// and a plugin agree, and an installed lida never looks into the tree it was built from.

#include <string>

namespace lida {

// The directory of the framework library this process loaded: <prefix>/<libdir> when
// installed, <build>/lib in a build tree; "" when it cannot be told.
std::string framework_library_dir();

// <prefix>/share/lida of the installed lida whose framework library this process loaded, when
// that directory exists; "" in a build tree.
std::string installed_data_dir();

// The source tree of the build tree this process runs from (the framework library is the build
// tree's own <build>/lib); "" for an installed lida.
std::string build_source_dir();

// Where a bundled file or directory is (whether or not it exists): <prefix>/share/lida/`installed`
// for an installed lida, <source tree>/`source` in a build tree; "" when the framework library
// cannot be located. E.g. bundled_path("plots", "tools/plots").
std::string bundled_path(const std::string& installed, const std::string& source);

}  // namespace lida
