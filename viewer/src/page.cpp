#include <lida/viewer/page.hpp>

#include <cstddef>
#include <string_view>

#include <nlohmann/json.hpp>

#include <lida/error.hpp>

namespace lida::viewer {
namespace detail {
// viewer/build.mjs: the page with its scripts and styles, in parts.
extern const std::string_view kPageTemplate[];
extern const std::size_t kPageTemplateParts;
}  // namespace detail

namespace {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// JSON inside a <script> element: "<" occurs only inside JSON strings, where \u003c means
// the same, and then no "</script" or "<!--" can end or change the element.
void append_script_json(std::string& out, std::string_view json) {
  std::size_t from = 0;
  for (std::size_t at = json.find('<'); at != std::string_view::npos; at = json.find('<', from)) {
    out.append(json.substr(from, at - from));
    out += "\\u003c";
    from = at + 1;
  }
  out.append(json.substr(from));
}

}  // namespace

bool viewer_page_available() { return detail::kPageTemplateParts > 0; }

std::string viewer_page(const PageOptions& options) {
  if (!viewer_page_available()) throw RuntimeError(kViewerPageLeftOut);
  std::string page_template;
  for (std::size_t i = 0; i < detail::kPageTemplateParts; ++i) page_template.append(detail::kPageTemplate[i]);
  const std::string title = html_escape(options.title);
  const nlohmann::ordered_json config = {{"live", options.live}, {"title", options.title}};
  std::size_t trace_size = 2;
  if (!options.live)
    for (const auto& line : options.trace_lines) trace_size += line.size() + 1;
  std::string out;
  out.reserve(page_template.size() + trace_size + 256);
  std::size_t from = 0;
  while (true) {
    const std::size_t at = page_template.find('@', from);
    if (at == std::string::npos) break;
    const std::string_view rest = std::string_view(page_template).substr(at);
    std::string_view placeholder;
    for (std::string_view p : {"@TITLE@", "@CONFIG@", "@TRACE@"})
      if (rest.substr(0, p.size()) == p) placeholder = p;
    out.append(page_template, from, at - from);
    if (placeholder.empty()) {
      out += '@';
      from = at + 1;
      continue;
    }
    if (placeholder == "@TITLE@") {
      out += title;
    } else if (placeholder == "@CONFIG@") {
      append_script_json(out, config.dump());
    } else {
      out += '[';
      if (!options.live) {
        bool first = true;
        for (const auto& line : options.trace_lines) {
          if (!first) out += ",\n";
          first = false;
          append_script_json(out, line);
        }
      }
      out += ']';
    }
    from = at + placeholder.size();
  }
  out.append(page_template, from, std::string::npos);
  return out;
}

}  // namespace lida::viewer
