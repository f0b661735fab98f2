#include "lida/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "lida/error.hpp"

namespace lida {

const std::string& Logger::name() const {
  static const std::string none;
  return impl_ ? impl_->name() : none;
}

spdlog::level::level_enum LogLevels::level_for(const std::string& logger) const {
  auto it = per_logger.find(logger);
  return it == per_logger.end() ? default_level : it->second;
}

bool parse_level(const std::string& text, spdlog::level::level_enum& out) {
  static const std::pair<const char*, spdlog::level::level_enum> table[] = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug}, {"info", spdlog::level::info},
      {"warn", spdlog::level::warn},   {"warning", spdlog::level::warn}, {"error", spdlog::level::err},
      {"critical", spdlog::level::critical}, {"off", spdlog::level::off}};
  for (const auto& [name, lvl] : table)
    if (text == name) {
      out = lvl;
      return true;
    }
  return false;
}

const char* level_names() { return "trace, debug, info, warn, error, critical, off"; }

void LogOptions::apply_to(LogLevels& levels) const {
  if (default_level) levels.default_level = *default_level;
  for (const auto& [name, lvl] : per_logger) levels.per_logger[name] = lvl;
}

std::string add_log_option(LogOptions& options, const std::string& text) {
  const auto eq = text.find('=');
  const std::string name = eq == std::string::npos ? std::string() : text.substr(0, eq);
  const std::string value = eq == std::string::npos ? text : text.substr(eq + 1);
  spdlog::level::level_enum lvl{};
  if (!parse_level(value, lvl)) return "unknown level '" + value + "' (expected one of " + level_names() + ")";
  if (eq != std::string::npos && name.empty()) return "no logger name before '=' (lida.<module>=LEVEL)";
  if (name.empty())
    options.default_level = lvl;
  else
    options.per_logger[name] = lvl;
  return std::string();
}

LogOptions parse_log_options(const std::vector<std::string>& texts) {
  LogOptions options;
  for (const auto& t : texts)
    if (const std::string why = add_log_option(options, t); !why.empty())
      throw ConfigError({Diagnostic{"--log " + t, 0, 0, "", why}});
  return options;
}

LogHub::LogHub(const Clock* clock, spdlog::sink_ptr sink) : clock_(clock), sink_(std::move(sink)) {
  if (!sink_) sink_ = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink_->set_pattern("[%l] [%n] %v");
  sink_->set_level(spdlog::level::trace);
}

Logger LogHub::get(const std::string& name) {
  auto it = loggers_.find(name);
  if (it == loggers_.end()) {
    auto l = std::make_shared<spdlog::logger>(name, sink_);
    l->set_level(levels_.level_for(name));
    it = loggers_.emplace(name, std::move(l)).first;
  }
  return Logger(it->second, clock_);
}

void LogHub::set_levels(const LogLevels& levels) {
  levels_ = levels;
  for (auto& [name, l] : loggers_) l->set_level(levels_.level_for(name));
}

}  // namespace lida
