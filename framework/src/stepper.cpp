#include "lida/stepper.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>

namespace lida {
namespace {

const char* const kCommandList = "Enter, t [N], c, p [module], b [KIND key=value...], d N, q, h";

const char* const kHelp =
    "commands:\n"
    "  Enter                   run to the end of the next cognitive cycle and print a digest of it\n"
    "  t [N]                   run one tick (or N)\n"
    "  c                       continue to the end of the run\n"
    "  p [module]              print a module's summary (p alone: the agent; p world: the world)\n"
    "  b KIND [key=value]...   stop after the tick of an event of KIND whose data have these values\n"
    "  b                       list the breakpoints\n"
    "  d N                     delete breakpoint N\n"
    "  q                       quit\n"
    "  h                       this help\n";

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A whole number in `text` and nothing else.
bool parse_int(const std::string& text, std::int64_t& value) {
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && p == end;
}

bool parse_double(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && p == end && !text.empty();
}

// A JSON value as a breakpoint compares it: a string without its quotes, anything else as
// nlohmann::json prints it.
std::string printed(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

const Json* field(const Json& data, const std::string& key) {
  if (!data.is_object()) return nullptr;
  if (auto it = data.find(key); it != data.end()) return &*it;
  // A dotted path into nested objects (content.object-wanted), when no key has the dots.
  const Json* at = &data;
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (!at->is_object()) return nullptr;
    auto it = at->find(part);
    if (it == at->end()) return nullptr;
    at = &*it;
    if (dot == std::string::npos) return at;
    from = dot + 1;
  }
}

void format_value(const Json& v, std::string& out) {
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    out += buf;
  } else if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    out += s.empty() ? "\"\"" : s;
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [k, x] : v.items()) {
      if (!first) out += ", ";
      first = false;
      out += k + '=';
      format_value(x, out);
    }
    out += '}';
  } else if (v.is_array() && !v.empty() && v[0].is_object()) {
    // A list of records (the coalitions of a broadcast): how many, to keep the line short.
    out += "[" + std::to_string(v.size()) + (v.size() == 1 ? " object]" : " objects]");
  } else if (v.is_array()) {
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out += ", ";
      format_value(v[i], out);
    }
    out += ']';
  } else {
    out += v.dump();
  }
}

}  // namespace

bool Breakpoint::matches(const Event& e) const {
  if (e.kind != kind) return false;
  for (const auto& [key, value] : fields) {
    const Json* v = field(e.data, key);
    if (v == nullptr) return false;
    // A number matches a number of the same value however it is written (1 and 1.0).
    double number = 0.0;
    if (v->is_number() && parse_double(value, number)) {
      if (v->get<double>() != number) return false;
    } else if (printed(*v) != value) {
      return false;
    }
  }
  return true;
}

std::string Breakpoint::text() const {
  std::string s = kind;
  for (const auto& [key, value] : fields) s += " " + key + "=" + value;
  return s;
}

StepControl::StepControl(Agent& agent, std::int64_t max_ticks)
    : agent_(agent), end_tick_(agent.current_tick() + max_ticks), kinds_(digest_kinds()) {
  // An agent that counts its cycles by another event (ticks.cycle_event) shows that one first.
  const std::string& cycle_event = agent.config().ticks.cycle_event;
  if (std::none_of(kinds_.begin(), kinds_.end(), [&](const auto& k) { return k.first == cycle_event; }))
    kinds_.insert(kinds_.begin(), {cycle_event, "cycle event"});
  agent_.add_sink(this);
}

StepControl::~StepControl() { agent_.remove_sink(this); }

const std::vector<std::pair<std::string, std::string>>& StepControl::digest_kinds() {
  static const std::vector<std::pair<std::string, std::string>> kinds = {
      {"broadcast", "winner"},
      {"action_selected", "behaviour selected"},
      {"motor_plan", "motor plan"},
      {"motor_plan_done", "plan done"},
      {"estimate", "estimate"},
  };
  return kinds;
}

std::string StepControl::format_data(const Json& data, std::size_t width) {
  std::string out;
  if (data.is_object()) {
    bool first = true;
    for (const auto& [k, v] : data.items()) {
      if (!first) out += ' ';
      first = false;
      out += k + '=';
      format_value(v, out);
    }
  } else {
    format_value(data, out);
  }
  if (out.size() > width) {
    std::size_t n = width > 3 ? width - 3 : 0;
    while (n > 0 && (static_cast<unsigned char>(out[n]) & 0xC0) == 0x80) --n;  // not inside a UTF-8 character
    out = out.substr(0, n) + "...";
  }
  return out;
}

bool StepControl::wants(const std::string& kind) const {
  for (const auto& [k, label] : kinds_)
    if (k == kind) return true;
  return std::any_of(breakpoints_.begin(), breakpoints_.end(), [&](const Breakpoint& b) { return b.kind == kind; });
}

void StepControl::on_event(const Event& e) {
  for (const auto& [k, label] : kinds_) {
    if (k == e.kind) {
      recent_.push_back(e);
      break;
    }
  }
  for (Breakpoint& b : breakpoints_) {
    if (!b.matches(e)) continue;
    ++b.hits;
    if (hit_ == 0) {
      hit_ = b.id;
      hit_event_ = e;
    }
  }
}

std::int64_t StepControl::run(const std::function<bool()>& until, std::int64_t max_ticks, std::ostream& out) {
  hit_ = 0;
  const auto stopped = [&] { return stop_ && stop_(); };
  if (stopped()) return 0;
  const std::int64_t ran = agent_.run_until([&] { return hit_ != 0 || until() || stopped(); },
                                            std::min(max_ticks, remaining()));
  if (hit_ != 0) {
    auto b = std::find_if(breakpoints_.begin(), breakpoints_.end(), [&](const Breakpoint& x) { return x.id == hit_; });
    out << "breakpoint " << hit_ << " (" << (b == breakpoints_.end() ? hit_event_.kind : b->text()) << ") hit at tick "
        << hit_event_.tick << " cycle " << hit_event_.cycle << ": " << hit_event_.module << " " << hit_event_.kind << " "
        << format_data(hit_event_.data, 130) << "\n";
  }
  return ran;
}

void StepControl::digest(std::int64_t from_tick, std::ostream& out) const {
  const std::int64_t to_tick = agent_.current_tick();
  out << "ticks " << from_tick << " to " << to_tick << ", cycle " << agent_.current_cycle() << ":\n";
  bool any = false;
  for (const auto& [kind, label] : kinds_) {
    const Event* last = nullptr;
    std::size_t count = 0;
    for (const Event& e : recent_) {
      if (e.kind != kind) continue;
      last = &e;
      ++count;
    }
    if (last == nullptr) continue;
    any = true;
    out << "  " << label << " [" << kind << ", tick " << last->tick;
    if (count > 1) out << ", last of " << count;
    out << "]: " << format_data(last->data, 110) << "\n";
  }
  if (!any) {
    out << "  none of these events in these ticks:";
    for (const auto& k : kinds_) out << " " << k.first;
    out << "\n";
  }
}

StepControl::Result StepControl::breakpoint_command(const std::vector<std::string>& words, std::ostream& out) {
  if (words.size() == 1) {
    if (breakpoints_.empty()) {
      out << "no breakpoints\n";
      return Result::kDone;
    }
    out << "breakpoints:\n";
    for (const Breakpoint& b : breakpoints_)
      out << "  " << b.id << ": " << b.text() << " (" << b.hits << (b.hits == 1 ? " hit" : " hits") << ")\n";
    return Result::kDone;
  }
  Breakpoint b;
  b.kind = words[1];
  for (std::size_t i = 2; i < words.size(); ++i) {
    const std::size_t eq = words[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      out << "b: expected key=value after the event kind, got '" << words[i] << "'\n";
      return Result::kError;
    }
    b.fields.emplace_back(words[i].substr(0, eq), words[i].substr(eq + 1));
  }
  b.id = next_breakpoint_++;
  breakpoints_.push_back(b);
  out << "breakpoint " << b.id << ": " << b.text() << "\n";
  return Result::kDone;
}

StepControl::Result StepControl::delete_command(const std::vector<std::string>& words, std::ostream& out) {
  std::int64_t id = 0;
  if (words.size() != 2 || !parse_int(words[1], id)) {
    out << "d: expected one breakpoint number, got '" << (words.size() > 1 ? words[1] : "") << "'\n";
    return Result::kError;
  }
  auto it = std::find_if(breakpoints_.begin(), breakpoints_.end(), [&](const Breakpoint& b) { return b.id == id; });
  if (it == breakpoints_.end()) {
    out << "d: no breakpoint " << id;
    if (breakpoints_.empty()) {
      out << " (no breakpoints)\n";
    } else {
      out << " (breakpoints:";
      for (const Breakpoint& b : breakpoints_) out << " " << b.id;
      out << ")\n";
    }
    return Result::kError;
  }
  out << "deleted breakpoint " << it->id << ": " << it->text() << "\n";
  breakpoints_.erase(it);
  return Result::kDone;
}

void StepControl::print_command(const std::vector<std::string>& words, std::ostream& out) const {
  if (words.size() == 1) {
    out << agent_.summary();
    return;
  }
  const std::string& name = words[1];
  const std::string s = agent_.module_summary(name);
  if (s.empty()) {
    out << "no module '" << name << "'; modules:";
    for (const Module* m : agent_.modules()) out << " " << m->name();
    out << (agent_.world() ? " world" : "") << "\n";
  } else {
    out << name << ": " << s << (s.back() == '\n' ? "" : "\n");
  }
}

StepControl::Result StepControl::execute(const std::string& line, std::ostream& out) {
  const std::vector<std::string> words = split_words(line);
  const std::string cmd = words.empty() ? std::string() : words[0];
  const auto no_argument = [&] {
    if (words.size() <= 1) return true;
    out << cmd << ": takes no argument, got '" << words[1] << "'\n";
    return false;
  };
  if (cmd.empty()) {
    const std::int64_t cycle = agent_.current_cycle();
    const std::int64_t from = agent_.current_tick() + 1;
    recent_.clear();
    const std::int64_t ran = run([&] { return agent_.current_cycle() > cycle; }, remaining(), out);
    if (ran > 0) digest(from, out);
    if (agent_.current_cycle() == cycle && finished()) out << "(no new cycle before the end of the run)\n";
    return Result::kDone;
  }
  if (cmd == "t") {
    std::int64_t n = 1;
    if (words.size() > 2) {
      out << "t: expected at most one number of ticks, got '" << line << "'\n";
      return Result::kError;
    }
    if (words.size() == 2 && (!parse_int(words[1], n) || n < 1)) {
      out << "t: the number of ticks must be a whole number of at least 1, got '" << words[1] << "'\n";
      return Result::kError;
    }
    run([] { return false; }, n, out);
    return Result::kDone;
  }
  if (cmd == "c") {
    if (!no_argument()) return Result::kError;
    run([] { return false; }, remaining(), out);
    return Result::kDone;
  }
  if (cmd == "p") {
    if (words.size() > 2) {
      out << "p: expected at most one module name, got '" << line << "'\n";
      return Result::kError;
    }
    print_command(words, out);
    return Result::kDone;
  }
  if (cmd == "b") return breakpoint_command(words, out);
  if (cmd == "d") return delete_command(words, out);
  if (cmd == "q") {
    if (!no_argument()) return Result::kError;
    return Result::kQuit;
  }
  if (cmd == "h") {
    out << kHelp;
    return Result::kDone;
  }
  out << "unknown command '" << cmd << "'; commands: " << kCommandList << "\n";
  return Result::kError;
}

void StepControl::run_to_end(std::ostream& out) {
  // Nobody is left to resume the run: breakpoints no longer stop it.
  const std::vector<Breakpoint> kept = std::move(breakpoints_);
  breakpoints_.clear();
  run([] { return false; }, remaining(), out);
  breakpoints_ = kept;
}

Stepper::Stepper(Agent& agent, std::istream& in, std::ostream& out, std::int64_t max_ticks, bool echo)
    : read_([&in, &out, echo](const std::string& prompt, std::string& line) {
        out << prompt << std::flush;
        if (!std::getline(in, line)) return false;
        if (echo) out << line << "\n";
        return true;
      }),
      out_(out),
      control_(agent, max_ticks) {}

Stepper::Stepper(Agent& agent, LineReader read, std::ostream& out, std::int64_t max_ticks)
    : read_(std::move(read)), out_(out), control_(agent, max_ticks) {}

void Stepper::set_stop(std::function<bool()> stop) {
  stop_ = stop;
  control_.set_stop(std::move(stop));
}

std::string Stepper::prompt() const {
  const Agent& a = control_.agent();
  return "lida[tick " + std::to_string(a.current_tick()) + " cycle " + std::to_string(a.current_cycle()) + "]> ";
}

bool Stepper::run() {
  const auto stopped = [&] { return stop_ && stop_(); };
  out_ << "stepping: Enter = next cycle, t [N] = tick(s), c = continue, p <module> = print, b = breakpoints, "
          "q = quit, h = help\n";
  while (!control_.finished() && !stopped()) {
    std::string line;
    if (!read_(prompt(), line)) {
      out_ << "\n(end of input: continuing)\n";
      control_.run_to_end(out_);
      break;
    }
    if (stopped()) break;
    if (control_.execute(line, out_) == StepControl::Result::kQuit) {
      out_ << "quit at tick " << control_.agent().current_tick() << "\n";
      return true;
    }
  }
  const Agent& a = control_.agent();
  out_ << "done at tick " << a.current_tick() << " cycle " << a.current_cycle() << "\n";
  return false;
}

}  // namespace lida
