#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace lida {

// The agent's clock as loggers see it.
struct Clock {
  std::int64_t tick = 0;
  std::int64_t cycle = 0;
};

// A named logger (`lida.<module>`) whose every line carries the agent's tick and cognitive
// cycle. Loggers belong to one agent, not to spdlog's global registry, so two agents in a
// process keep their own levels and clocks.
class Logger {
 public:
  Logger() = default;
  Logger(std::shared_ptr<spdlog::logger> impl, const Clock* clock) : impl_(std::move(impl)), clock_(clock) {}

  bool enabled(spdlog::level::level_enum lvl) const { return impl_ && impl_->should_log(lvl); }
  template <class... A>
  void log(spdlog::level::level_enum lvl, fmt::format_string<A...> f, A&&... a) const {
    if (!enabled(lvl)) return;
    impl_->log(lvl, "[tick {} cycle {}] {}", clock_ ? clock_->tick : 0, clock_ ? clock_->cycle : 0,
               fmt::format(f, std::forward<A>(a)...));
  }
  template <class... A>
  void trace(fmt::format_string<A...> f, A&&... a) const { log(spdlog::level::trace, f, std::forward<A>(a)...); }
  template <class... A>
  void debug(fmt::format_string<A...> f, A&&... a) const { log(spdlog::level::debug, f, std::forward<A>(a)...); }
  template <class... A>
  void info(fmt::format_string<A...> f, A&&... a) const { log(spdlog::level::info, f, std::forward<A>(a)...); }
  template <class... A>
  void warn(fmt::format_string<A...> f, A&&... a) const { log(spdlog::level::warn, f, std::forward<A>(a)...); }
  template <class... A>
  void error(fmt::format_string<A...> f, A&&... a) const { log(spdlog::level::err, f, std::forward<A>(a)...); }
  const std::string& name() const;
  spdlog::logger* impl() const { return impl_.get(); }

 private:
  std::shared_ptr<spdlog::logger> impl_;
  const Clock* clock_ = nullptr;
};

// Levels: a default plus per-logger overrides ("lida.pam" → debug).
struct LogLevels {
  spdlog::level::level_enum default_level = spdlog::level::info;
  std::map<std::string, spdlog::level::level_enum> per_logger;
  spdlog::level::level_enum level_for(const std::string& logger) const;
};

// Parses "debug", "info", ...; returns false for an unknown name.
bool parse_level(const std::string& text, spdlog::level::level_enum& out);
const char* level_names();

// The levels the command line asks for (`--log LEVEL`, `--log lida.<module>=LEVEL`), laid over
// an agent's own once its configuration is built: they change no configuration file, only what
// the agent's loggers print.
struct LogOptions {
  std::optional<spdlog::level::level_enum> default_level;
  std::map<std::string, spdlog::level::level_enum> per_logger;
  bool empty() const { return !default_level && per_logger.empty(); }
  void apply_to(LogLevels& levels) const;
};

// Reads one `--log` value into `options`: "debug" the default level, "lida.pam=trace" one
// logger's; a later value wins. Returns "" or what is wrong: "unknown level 'loud' (expected
// one of trace, …)".
std::string add_log_option(LogOptions& options, const std::string& text);

// Every `--log` value in order. Throws ConfigError naming the value:
// "--log lida.pam=loud: unknown level 'loud' (expected one of …)".
LogOptions parse_log_options(const std::vector<std::string>& texts);

// Owns the sinks of one agent's loggers (stderr by default).
class LogHub {
 public:
  explicit LogHub(const Clock* clock, spdlog::sink_ptr sink = nullptr);
  Logger get(const std::string& name);
  void set_levels(const LogLevels& levels);
  const LogLevels& levels() const { return levels_; }
  spdlog::sink_ptr sink() const { return sink_; }

 private:
  const Clock* clock_;
  spdlog::sink_ptr sink_;
  LogLevels levels_;
  std::map<std::string, std::shared_ptr<spdlog::logger>> loggers_;
};

}  // namespace lida
