#include "lida/world.hpp"

#include "lida/messages.hpp"

namespace lida {

double TrialSettings::get(const std::string& name, double fallback) const {
  for (const auto& [k, v] : values)
    if (k == name) return v;
  return fallback;
}

namespace {
std::size_t find_channel(const std::vector<Channel>& chans, const std::string& name, const char* what) {
  for (std::size_t i = 0; i < chans.size(); ++i)
    if (chans[i].name == name) return i;
  std::string known;
  std::vector<std::string> names;
  for (const auto& c : chans) {
    known += (known.empty() ? "" : ", ") + c.name;
    names.push_back(c.name);
  }
  const std::string hint = did_you_mean(name, names);
  throw ConfigError(std::string("the world has no ") + what + " channel '" + name + "' (it has: " + known + ")" +
                    (hint.empty() ? "" : "; " + hint));
}
}  // namespace

std::size_t Environment::sensor_index(const std::string& name) const {
  return find_channel(sensors(), name, "sensor");
}
std::size_t Environment::actuator_index(const std::string& name) const {
  return find_channel(actuators(), name, "actuator");
}

const std::vector<Channel>& World::signals() const {
  static const std::vector<Channel> none;
  return none;
}

std::vector<SceneBody> World::scene() const { return {}; }

void World::scene_poses(std::vector<ScenePose>& out) const { out.clear(); }

void World::signal(std::size_t index, double /*value*/) {
  const std::size_t n = signals().size();
  if (n == 0) throw ConfigError("the world has no signals (signal " + std::to_string(index) + " was sent)");
  throw ConfigError("the world declares " + std::to_string(n) + " signals but does not implement signal() (signal " +
                    std::to_string(index) + " was sent)");
}

std::size_t World::signal_index(const std::string& name) const {
  const std::vector<Channel>& chans = signals();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < chans.size(); ++i) {
    if (chans[i].name == name) return i;
    names.push_back(chans[i].name);
  }
  if (names.empty()) throw ConfigError("the world has no signal '" + name + "' (it has no signals)");
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  const std::string hint = did_you_mean(name, names);
  throw ConfigError("the world has no signal '" + name + "'" + (hint.empty() ? "" : " (" + hint + ")") +
                    " (it has: " + known + ")");
}

double World::truth_value(const std::string& name) const {
  const std::size_t i = find_channel(truths(), name, "ground-truth");
  std::vector<double> v(truths().size());
  truth(v);
  return v[i];
}

}  // namespace lida
