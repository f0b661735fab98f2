#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lida/params.hpp"

namespace lida {

// A named scalar channel of a world: a sensor, an actuator or a ground-truth quantity.
// A categorical channel names its categories; its value is the index of the current one
// (0 for categories[0], ...), so that a feature detector can test `is: food`. Empty: a
// numeric channel. A family of channels NAME[0] … NAME[n-1] (a grid of cells) is addressed
// by a detector as `channel: NAME, index: i`.
struct Channel {
  std::string name;
  std::string unit;
  std::string doc;
  std::vector<std::string> categories{};
};

// Settings of one trial that a protocol hands to the world (object mass, ...), by name.
struct TrialSettings {
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> values;
  double get(const std::string& name, double fallback) const;
};

// What the agent may touch: the body's senses and its motor plant. Modules reach the world
// only through this interface, so ground truth cannot leak into cognition.
class Environment {
 public:
  virtual ~Environment() = default;
  virtual const std::vector<Channel>& sensors() const = 0;
  virtual const std::vector<Channel>& actuators() const = 0;
  // Reads every sensor channel into `out` (size sensors().size()).
  virtual void sense(std::vector<double>& out) const = 0;
  // Sets actuator `index` (an index into actuators()); it holds until changed.
  virtual void command(std::size_t index, double value) = 0;
  std::size_t sensor_index(const std::string& name) const;    // throws ConfigError if absent
  std::size_t actuator_index(const std::string& name) const;  // throws ConfigError if absent
};

// A world's 3-D scene as the experimenter sees it (a trace with `--trace-world`, a viewer):
// rigid bodies made of boxes. Lengths in metres, z up; a quaternion is (w, x, y, z).
struct SceneBox {
  std::array<double, 3> size{};              // full edge lengths
  std::array<double, 3> p{};                 // centre, in the body's frame
  std::array<double, 4> q{1.0, 0.0, 0.0, 0.0};  // orientation in the body's frame
};
struct SceneBody {
  std::string name;   // unique in the scene (a URDF link's name, "object", "table")
  std::string kind;   // "link", "finger", "object", "table" or "base"
  std::string color;  // "#rrggbb"
  std::vector<SceneBox> boxes;
};
// Where a body's frame is, in the world frame.
struct ScenePose {
  std::array<double, 3> p{};
  std::array<double, 4> q{1.0, 0.0, 0.0, 0.0};
};

// A world: an environment plus what only the experimenter sees, and its own clock.
class World : public Environment {
 public:
  // Reads the validated parameters; collects problems in `diag`.
  virtual void configure(const Params& params, Diagnostics& diag) = 0;
  // Puts the world into the start state of a trial.
  virtual void reset(const TrialSettings& trial) = 0;
  // Advances the world by one agent tick under the current actuator values.
  virtual void advance() = 0;
  virtual const std::vector<Channel>& truths() const = 0;
  virtual void truth(std::vector<double>& out) const = 0;
  // A one-paragraph description of the current state, for logs and the step prompt.
  virtual std::string summary() const = 0;
  double truth_value(const std::string& name) const;

  // What the experimenter can do to the world during a trial besides reset(): named scalar
  // signals (a tone, showing the agent the result of a trial). They belong to World, not to
  // Environment, so no module can send one. None by default.
  virtual const std::vector<Channel>& signals() const;  // default: an empty list
  // Sends signal `index` (an index into signals()) with `value`. The default throws
  // ConfigError (the world has no signals).
  virtual void signal(std::size_t index, double value);
  // Throws ConfigError naming the world's signals (with "did you mean") if absent.
  std::size_t signal_index(const std::string& name) const;

  // The bodies of the world's 3-D scene as they are built now (after reset()). Ground truth,
  // like truths(): World, not Environment, so no module sees it. Empty by default (a world
  // without 3-D geometry).
  virtual std::vector<SceneBody> scene() const;
  // Each body's pose now, one per scene() body in its order, into `out` (resized). The
  // default clears `out`.
  virtual void scene_poses(std::vector<ScenePose>& out) const;
};

}  // namespace lida
