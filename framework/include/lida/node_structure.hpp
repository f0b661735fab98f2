#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lida/activation.hpp"

namespace lida {

// A node: a concept (an object, a feeling, an event) with an activation.
struct Node {
  std::string label;
  Activatible act;
  double incentive_salience = 0.0;  // signed: how much the agent wants (+) or avoids (−) it
};

// A directed, categorised link between two nodes (by label).
struct Link {
  std::string source;
  std::string sink;
  std::string category;  // e.g. "lateral", "feature-of", "causes"
  Activatible act;
  double weight = 1.0;   // share of the source's activation passed along the link
};

// Nodes and links, kept in insertion order (so that iteration, and everything built on it,
// is deterministic). The content of PAM, the workspace buffers, coalitions and broadcasts.
class NodeStructure {
 public:
  // Adds a node, or returns the existing one with that label.
  Node& add_node(const std::string& label, double activation = 0.0);
  // Adds a link between two existing nodes (throws ConfigError if either is missing).
  Link& add_link(const std::string& source, const std::string& sink, const std::string& category,
                 double activation = 0.0, double weight = 1.0);
  Node* find(const std::string& label);
  const Node* find(const std::string& label) const;
  bool contains(const std::string& label) const { return find(label) != nullptr; }
  bool remove(const std::string& label);  // the node and every link touching it

  const std::vector<Node>& nodes() const { return nodes_; }
  std::vector<Node>& nodes() { return nodes_; }
  const std::vector<Link>& links() const { return links_; }
  std::vector<Link>& links() { return links_; }
  std::vector<const Link*> links_from(const std::string& source) const;
  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  void clear();

  // Merges `other` in: new nodes and links are copied; for existing ones the activation
  // becomes the larger of the two (the Java framework's default merge).
  void merge(const NodeStructure& other);
  // Decays every node and link, then drops those below their removal threshold.
  // Returns how many nodes were dropped.
  std::size_t decay(std::int64_t ticks);
  // The subgraph around `origins`: a copy of every node within `depth` links of an origin
  // (links followed in either direction; depth 0 gives the origins alone) and of every link
  // whose source and sink are both taken. Origins not in this structure are skipped; a node
  // that is not an origin is taken (and followed further) only when its activation is at
  // least `min_activation`. Nodes and links keep this structure's order.
  NodeStructure neighbourhood(const std::vector<std::string>& origins, int depth, double min_activation = 0.0) const;
  // Mean over nodes of (activation + |incentive salience|) / 2; 0 when empty.
  double mean_salience() const;

  std::string summary() const;

 private:
  void reindex();
  std::vector<Node> nodes_;
  std::vector<Link> links_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace lida
