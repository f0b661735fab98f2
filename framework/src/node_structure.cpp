#include "lida/node_structure.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lida/error.hpp"

namespace lida {

Node& NodeStructure::add_node(const std::string& label, double activation) {
  auto it = index_.find(label);
  if (it != index_.end()) return nodes_[it->second];
  Node n;
  n.label = label;
  n.act.set_activation(activation);
  index_[label] = nodes_.size();
  nodes_.push_back(std::move(n));
  return nodes_.back();
}

Link& NodeStructure::add_link(const std::string& source, const std::string& sink, const std::string& category,
                              double activation, double weight) {
  if (!contains(source)) throw ConfigError("link source '" + source + "' is not a node");
  if (!contains(sink)) throw ConfigError("link sink '" + sink + "' is not a node");
  for (auto& l : links_)
    if (l.source == source && l.sink == sink && l.category == category) return l;
  Link l;
  l.source = source;
  l.sink = sink;
  l.category = category;
  l.act.set_activation(activation);
  l.weight = weight;
  links_.push_back(std::move(l));
  return links_.back();
}

Node* NodeStructure::find(const std::string& label) {
  auto it = index_.find(label);
  return it == index_.end() ? nullptr : &nodes_[it->second];
}

const Node* NodeStructure::find(const std::string& label) const {
  auto it = index_.find(label);
  return it == index_.end() ? nullptr : &nodes_[it->second];
}

bool NodeStructure::remove(const std::string& label) {
  auto it = index_.find(label);
  if (it == index_.end()) return false;
  nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(it->second));
  std::erase_if(links_, [&](const Link& l) { return l.source == label || l.sink == label; });
  reindex();
  return true;
}

std::vector<const Link*> NodeStructure::links_from(const std::string& source) const {
  std::vector<const Link*> out;
  for (const auto& l : links_)
    if (l.source == source) out.push_back(&l);
  return out;
}

void NodeStructure::clear() {
  nodes_.clear();
  links_.clear();
  index_.clear();
}

void NodeStructure::reindex() {
  index_.clear();
  for (std::size_t i = 0; i < nodes_.size(); ++i) index_[nodes_[i].label] = i;
}

void NodeStructure::merge(const NodeStructure& other) {
  for (const auto& n : other.nodes_) {
    Node* mine = find(n.label);
    if (mine == nullptr) {
      index_[n.label] = nodes_.size();
      nodes_.push_back(n);
    } else {
      mine->act.set_activation(std::max(mine->act.activation(), n.act.activation()));
      mine->incentive_salience = n.incentive_salience;
    }
  }
  for (const auto& l : other.links_) {
    auto it = std::find_if(links_.begin(), links_.end(), [&](const Link& x) {
      return x.source == l.source && x.sink == l.sink && x.category == l.category;
    });
    if (it == links_.end())
      links_.push_back(l);
    else
      it->act.set_activation(std::max(it->act.activation(), l.act.activation()));
  }
}

std::size_t NodeStructure::decay(std::int64_t ticks) {
  for (auto& n : nodes_) n.act.decay(ticks);
  for (auto& l : links_) l.act.decay(ticks);
  std::vector<std::string> gone;
  for (const auto& n : nodes_)
    if (n.act.removable()) gone.push_back(n.label);
  std::erase_if(links_, [](const Link& l) { return l.act.removable(); });
  for (const auto& g : gone) remove(g);
  return gone.size();
}

NodeStructure NodeStructure::neighbourhood(const std::vector<std::string>& origins, int depth,
                                          double min_activation) const {
  // Breadth-first over node indices; `taken` marks what the result holds.
  std::vector<bool> taken(nodes_.size(), false);
  std::vector<std::size_t> frontier;
  for (const auto& o : origins) {
    auto it = index_.find(o);
    if (it != index_.end() && !taken[it->second]) {
      taken[it->second] = true;
      frontier.push_back(it->second);
    }
  }
  for (int d = 0; d < depth && !frontier.empty(); ++d) {
    std::vector<std::size_t> next;
    for (std::size_t i : frontier) {
      const std::string& label = nodes_[i].label;
      for (const auto& l : links_) {
        const std::string* other = l.source == label ? &l.sink : l.sink == label ? &l.source : nullptr;
        if (other == nullptr) continue;
        const std::size_t j = index_.at(*other);
        if (taken[j] || nodes_[j].act.activation() < min_activation) continue;
        taken[j] = true;
        next.push_back(j);
      }
    }
    frontier = std::move(next);
  }
  NodeStructure out;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (taken[i]) {
      out.index_[nodes_[i].label] = out.nodes_.size();
      out.nodes_.push_back(nodes_[i]);
    }
  for (const auto& l : links_)
    if (out.contains(l.source) && out.contains(l.sink)) out.links_.push_back(l);
  return out;
}

double NodeStructure::mean_salience() const {
  if (nodes_.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& n : nodes_) sum += (n.act.activation() + std::abs(n.incentive_salience)) / 2.0;
  return sum / static_cast<double>(nodes_.size());
}

std::string NodeStructure::summary() const {
  if (nodes_.empty()) return "(empty)";
  std::ostringstream os;
  os.precision(3);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    os << (i ? ", " : "") << nodes_[i].label << "=" << nodes_[i].act.activation();
  if (!links_.empty()) os << "; " << links_.size() << " links";
  return os.str();
}

}  // namespace lida
