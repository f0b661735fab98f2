#pragma once

// The interfaces between the standard modules of a LIDA-style agent, and the data that
// flows through them. They are abstract and header-only, so a module built into lida and
// one loaded from a plugin can implement and use the same interface. Each interface has
// the name a manifest uses in `provides` and in connection specs (kInterface).

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "lida/node_structure.hpp"

namespace lida {

// One sample of every sensor channel of the environment.
struct SensoryFrame {
  std::int64_t tick = -1;  // when it was sampled; -1 before the first sample
  const std::vector<std::string>* channels = nullptr;
  std::vector<double> values;

  bool valid() const { return tick >= 0; }
  // The value of a channel; throws std::out_of_range for an unknown name.
  double value(const std::string& channel) const {
    if (channels != nullptr)
      for (std::size_t i = 0; i < channels->size(); ++i)
        if ((*channels)[i] == channel) return values.at(i);
    throw std::out_of_range("no sensor channel '" + channel + "'");
  }
};

// Holds the latest sensory data: for feature detectors (ventral stream) and for the
// sensory-motor system's online control (dorsal stream).
class SensoryMemory {
 public:
  static constexpr const char* kInterface = "lida.sensory_memory";
  virtual ~SensoryMemory() = default;
  virtual const SensoryFrame& latest() const = 0;
  virtual std::size_t channel_index(const std::string& channel) const = 0;  // throws ConfigError
};

// A coalition: content brought to the global workspace by an attention codelet.
struct Coalition {
  NodeStructure content;
  double activation = 0.0;
  std::string codelet;          // the attention codelet that formed it
  std::int64_t formed_tick = 0;
  std::uint64_t id = 0;         // formation order within the global workspace
};

// Receives every conscious broadcast.
class BroadcastListener {
 public:
  static constexpr const char* kInterface = "lida.broadcast_listener";
  virtual ~BroadcastListener() = default;
  virtual void receive_broadcast(const Coalition& winner) = 0;
};

// Receives percepts from perceptual associative memory.
class PerceptListener {
 public:
  static constexpr const char* kInterface = "lida.percept_listener";
  virtual ~PerceptListener() = default;
  virtual void receive_percept(const NodeStructure& percept) = 0;
};

// The workspace's current situational model, which attention codelets search.
class Workspace {
 public:
  static constexpr const char* kInterface = "lida.workspace";
  virtual ~Workspace() = default;
  virtual const NodeStructure& current_situational_model() const = 0;
  virtual const NodeStructure& perceptual_buffer() const = 0;
};

// Where coalitions compete for consciousness.
class GlobalWorkspace {
 public:
  static constexpr const char* kInterface = "lida.global_workspace";
  virtual ~GlobalWorkspace() = default;
  virtual void add_coalition(Coalition c) = 0;
};

// A behaviour: a scheme instantiated by a broadcast, competing for selection.
struct Behaviour {
  std::string scheme;
  std::string action;                          // the motor plan template to run
  std::vector<std::string> context;
  std::vector<std::string> result;
  std::map<std::string, double> arguments;     // from the scheme, passed to the motor plan
  std::vector<std::string> adding;             // nodes the scheme expects to appear after the action
  std::vector<std::string> deleting;           // nodes it expects to disappear
  double activation = 0.0;
  std::int64_t instantiated_tick = 0;
  std::uint64_t id = 0;
};

// Receives instantiated behaviours from procedural memory.
class BehaviourListener {
 public:
  static constexpr const char* kInterface = "lida.behaviour_listener";
  virtual ~BehaviourListener() = default;
  virtual void receive_behaviour(const Behaviour& b) = 0;
};

// Receives the behaviour action selection chose.
class ActionListener {
 public:
  static constexpr const char* kInterface = "lida.action_listener";
  virtual ~ActionListener() = default;
  virtual void receive_action(const Behaviour& selected) = 0;
};

// Named numbers that persist across the trials of an experiment: reset() of a trial keeps
// them; clear() (asked for by a protocol) restores the initial values.
class LongTermMemory {
 public:
  static constexpr const char* kInterface = "lida.long_term_memory";
  virtual ~LongTermMemory() = default;
  virtual bool has(const std::string& name) const = 0;
  virtual double get(const std::string& name) const = 0;  // throws std::out_of_range
  virtual void set(const std::string& name, double value) = 0;
  virtual void clear() = 0;
  virtual std::vector<std::string> names() const = 0;
};

// Receives a cue: content of the workspace (its nodes above a threshold) with which an
// episodic memory is probed for what it associates with it.
class CueListener {
 public:
  static constexpr const char* kInterface = "lida.cue_listener";
  virtual ~CueListener() = default;
  virtual void receive_cue(const NodeStructure& cue) = 0;
};

// Receives a local association: what an episodic memory recalled from a cue.
class LocalAssociationListener {
 public:
  static constexpr const char* kInterface = "lida.local_association_listener";
  virtual ~LocalAssociationListener() = default;
  virtual void receive_local_association(const NodeStructure& association) = 0;
};

// An episode of an episodic memory: the node labels of one broadcast content, with how often
// it was stored and recalled.
struct Episode {
  std::vector<std::string> labels;  // in the order they came
  std::uint64_t id = 0;             // storage order within its memory, from 1
  std::int64_t first_tick = 0;      // when it was first stored
  std::int64_t last_tick = 0;       // when it was last stored (a repeated broadcast)
  std::uint32_t writes = 0;         // how often it was stored
  std::uint32_t recalls = 0;        // how often a cue recalled it
};

// Receives episodes consolidated from a transient episodic memory (declarative memory).
class EpisodeListener {
 public:
  static constexpr const char* kInterface = "lida.episode_listener";
  virtual ~EpisodeListener() = default;
  virtual void receive_episode(const Episode& episode) = 0;
};

}  // namespace lida
