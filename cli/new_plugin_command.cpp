#include "new_plugin_command.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>

#include "option_checks.hpp"
#include "plugin_template.hpp"

namespace lida::cli {
namespace {

namespace fs = std::filesystem;

struct NewPluginOptions {
  std::string name;
  std::string dir = ".";
};

// Why `name` cannot name a plugin, "" when it can. The name is the library's (lib<name>.so),
// the CMake project's and target's, the C++ namespace of its code and the prefix of its types.
std::string name_problem(const std::string& name) {
  static const char* const kCppKeywords[] = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch", "char",
      "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr", "constinit",
      "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete", "do", "double",
      "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if",
      "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or",
      "or_eq", "private", "protected", "public", "register", "reinterpret_cast", "requires", "return", "short",
      "signed", "sizeof", "static", "static_assert", "static_cast", "struct", "switch", "template", "this",
      "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual",
      "void", "volatile", "wchar_t", "while", "xor", "xor_eq"};
  static const char* const kCmakeTargets[] = {"all", "clean", "depend", "edit_cache", "help", "install", "package",
                                              "package_source", "preinstall", "rebuild_cache", "test"};
  const auto is = [&](const auto& words) {
    return std::any_of(std::begin(words), std::end(words), [&](const char* w) { return name == w; });
  };
  const bool identifier =
      !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) != 0 &&
      std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; });
  if (!identifier)
    return "it names the library, its C++ namespace and its types, so it starts with a letter and has only letters, "
           "digits and '_'";
  if (name.size() > 64) return "it has more than 64 characters";
  if (name.find("__") != std::string::npos) return "C++ reserves names with '__'";
  if (is(kCppKeywords)) return "it is a C++ keyword, and the name is the plugin's C++ namespace";
  if (is(kCmakeTargets)) return "CMake reserves it as a target name, and the name is the plugin's target";
  if (name == "lida" || name == "std") return "it is the namespace of " + std::string(name == "lida" ? "lida" : "the C++ library");
  return std::string();
}

// The prefix lida is installed under when this binary is an installed one (PREFIX/bin/lida next
// to PREFIX/lib/cmake/lida), else "".
std::string install_prefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::string();
  const fs::path prefix = exe.parent_path().parent_path();
  return fs::is_directory(prefix / "lib" / "cmake" / "lida", ec) ? prefix.string() : std::string();
}

std::string with_name(std::string_view text, const std::string& name) {
  std::string out(text);
  for (std::size_t at = out.find("@NAME@"); at != std::string::npos; at = out.find("@NAME@", at + name.size()))
    out.replace(at, 6, name);
  return out;
}

int run_new_plugin(const NewPluginOptions& o, std::ostream& out, std::ostream& err) {
  if (const std::string why = name_problem(o.name); !why.empty()) {
    err << "lida: new-plugin: '" << o.name << "' cannot name a plugin: " << why << "\n";
    return 2;
  }
  const fs::path target = (fs::path(o.dir) / o.name).lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) {
      err << "lida: new-plugin: " << target.string() << " exists and is not a directory\n";
      return 2;
    }
    if (!fs::is_empty(target, ec) || ec) {
      err << "lida: new-plugin: " << target.string()
          << " exists and is not empty; choose another name or --dir (nothing was written)\n";
      return 2;
    }
  }
  fs::create_directories(target, ec);
  if (ec) {
    err << "lida: new-plugin: cannot create " << target.string() << ": " << ec.message() << "\n";
    return 2;
  }
  std::vector<std::string> written;
  for (const TemplateFile& f : plugin_template()) {
    const fs::path path = target / with_name(f.path, o.name);
    std::ofstream file(path, std::ios::binary);
    file << with_name(f.text, o.name);
    file.close();
    if (!file) {
      err << "lida: new-plugin: cannot write " << path.string() << ": " << std::strerror(errno) << "\n";
      return 1;
    }
    written.push_back(path.string());
  }
  const std::string prefix = install_prefix();
  const std::string shown_prefix = prefix.empty() ? "PREFIX" : prefix;
  out << "wrote the plugin " << o.name << " to " << target.string() << ":\n";
  for (const auto& w : written) out << "  " << w << "\n";
  out << "build and run it (" << (target / "README.md").string() << "):\n"
      << "  cd " << target.string() << "\n"
      << "  cmake -S . -B build -DCMAKE_PREFIX_PATH=" << shown_prefix << "\n"
      << "  cmake --build build\n"
      << "  " << (prefix.empty() ? "PREFIX/bin/lida" : (fs::path(prefix) / "bin" / "lida").string()) << " run " << o.name
      << ".yaml\n";
  if (prefix.empty())
    out << "(PREFIX: where lida is installed, `cmake --install <lida's build directory> --prefix PREFIX`)\n";
  return 0;
}

}  // namespace

void add_new_plugin_command(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<NewPluginOptions>();
  auto* sub = app.add_subcommand("new-plugin",
                                 "Write a plugin project (a module, a task, an agent file, CMakeLists.txt with "
                                 "find_package(lida), a README) into DIR/NAME; exit 2 for a bad name or a non-empty DIR/NAME");
  sub->add_option("name", o->name, "the plugin's name: its library lib<NAME>.so, its C++ namespace, its types <NAME>.*")
      ->required();
  sub->add_option("--dir", o->dir, "where the project's folder NAME goes (default: the current directory)")
      ->check(non_empty_path());
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream& err) { return run_new_plugin(*o, out, err); });
}

}  // namespace lida::cli
