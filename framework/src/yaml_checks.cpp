// What the YAML loader would otherwise pass silently: a repeated key (yaml-cpp keeps the first),
// a second document (YAML::Load reads only the first), a custom tag, and bytes that are not UTF-8.
//
// The checks read the parser's event stream rather than walking the loaded node tree: the stream
// is the only place where a second document is still visible, every node comes with its position
// and explicit tag, and an alias arrives as one event, so a file of nested aliases costs its length
// and not the size of its expansion.

#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "lida/yaml_source.hpp"

namespace lida::detail {
namespace {

std::string position(const std::string& file, const YAML::Mark& m) {
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

class DocumentChecker : public YAML::EventHandler {
 public:
  DocumentChecker(const std::string& file, Diagnostics& diag) : file_(file), diag_(diag) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    // yaml-cpp's parser does not consume a token that cannot start a node (a ',' outside a flow
    // collection): it reports a document of null there, again and again without end.
    if (documents_ > 0 && mark.pos == last_start_.pos) {
      stuck_ = true;
      return;
    }
    last_start_ = mark;
    if (++documents_ == 2)
      add(mark, "", "a second YAML document: a configuration file holds one (remove the '---' line or split the file)");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    static const std::string null_key = "~";
    node(mark, "", &null_key);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, "", nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t, const std::string& value) override {
    node(mark, tag, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    push(mark, tag, false);
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t, YAML::EmitterStyle::value) override {
    push(mark, tag, true);
  }
  void OnMapEnd() override { stack_.pop_back(); }

  // The parser stopped moving: `mark` is where, `text` the file.
  bool stuck(const std::string& text) {
    if (!stuck_) return false;
    const std::string at = last_start_.pos >= 0 && static_cast<std::size_t>(last_start_.pos) < text.size()
                               ? std::string(1, text[static_cast<std::size_t>(last_start_.pos)])
                               : std::string();
    add(last_start_, "", "invalid YAML: unexpected '" + at + "' where a value should start");
    return true;
  }

 private:
  // A map or sequence being read: its key path, and for a map whether the next node is a key.
  struct Frame {
    bool is_map = false;
    bool at_key = true;
    std::string path;
    std::string key;
    std::size_t index = 0;
    std::map<std::string, YAML::Mark> keys;
  };

  void add(const YAML::Mark& mark, const std::string& path, const std::string& msg) {
    diag_.add(Diagnostic{file_, mark.line + 1, mark.column + 1, path, msg});
  }

  // The key path of the node about to be read (a map key gets its map's path).
  std::string next_path() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (!f.is_map) return f.path + "[" + std::to_string(f.index) + "]";
    if (f.at_key) return f.path;
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }

  // Moves the enclosing collection past one node; `key` is the node's text when it is a scalar.
  void advance(const YAML::Mark& mark, const std::string* key) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (!f.is_map) {
      ++f.index;
      return;
    }
    if (f.at_key) {
      f.key = key ? *key : "?";
      if (key) {
        auto [it, fresh] = f.keys.emplace(*key, mark);
        if (!fresh) {
          const std::string where = f.path.empty() ? *key : f.path + "." + *key;
          add(mark, where, "duplicate key (first at " + position(file_, it->second) + ")");
        }
      }
    }
    f.at_key = !f.at_key;
  }

  void check_tag(const YAML::Mark& mark, const std::string& tag, const std::string& path) {
    // "?" is an untagged plain node, "!" an untagged quoted one; "!!str" and the like arrive expanded.
    if (tag.empty() || tag == "?" || tag == "!" || tag.rfind("tag:yaml.org,2002:", 0) == 0) return;
    add(mark, path, "unsupported YAML tag '" + tag + "' (a configuration file uses plain values)");
  }

  void node(const YAML::Mark& mark, const std::string& tag, const std::string* scalar) {
    const std::string path = next_path();
    check_tag(mark, tag, path);
    advance(mark, scalar);
  }

  void push(const YAML::Mark& mark, const std::string& tag, bool is_map) {
    const std::string path = next_path();
    check_tag(mark, tag, path);
    advance(mark, nullptr);
    Frame f;
    f.is_map = is_map;
    f.path = path;
    stack_.push_back(std::move(f));
  }

  const std::string& file_;
  Diagnostics& diag_;
  int documents_ = 0;
  YAML::Mark last_start_;
  bool stuck_ = false;
  std::vector<Frame> stack_;
};

}  // namespace

bool check_utf8(const std::string& text, const std::string& file, Diagnostics& diag) {
  int line = 1;
  int column = 1;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t len = 0;
    std::uint32_t cp = 0;
    std::uint32_t min = 0;
    if (c < 0x80) {
      len = 1;
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1Fu, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0Fu, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07u, min = 0x10000;
    }
    bool good = len > 0 && i + len <= n;
    for (std::size_t k = 1; good && k < len; ++k) {
      good = (s[i + k] & 0xC0) == 0x80;
      cp = (cp << 6) | (s[i + k] & 0x3Fu);
    }
    // Overlong forms, UTF-16 surrogates and code points past U+10FFFF are not UTF-8 either.
    if (good && len > 1) good = cp >= min && cp <= 0x10FFFF && (cp < 0xD800 || cp > 0xDFFF);
    if (!good) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      diag.add(Diagnostic{file, line, column, "",
                          std::string("invalid UTF-8 (byte ") + hex + " at offset " + std::to_string(i) + ")"});
      return false;
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += len;
  }
  return true;
}

void check_yaml_document(const std::string& text, const std::string& file, Diagnostics& diag) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentChecker checker(file, diag);
  while (parser.HandleNextDocument(checker)) {
    if (checker.stuck(text)) return;
  }
}

}  // namespace lida::detail
