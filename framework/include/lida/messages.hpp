#pragma once

// The wording shared by every reader of YAML in the framework and the libraries above it:
// how a node reads in a message, and what an unknown key or name is told.

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace lida {

// How a YAML node reads in an error message: "a map", "a list", "null", or the quoted scalar.
std::string describe_node(const YAML::Node& n);

// "did you mean 'x'?" for the closest candidate within a small edit distance, or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// "unknown key 'k' (did you mean 'x'?)", or "unknown key 'k'; expected one of: a b c" when
// no known key is close: the message of every reader of the framework's YAML maps.
std::string unknown_key_message(const std::string& key, const std::vector<std::string>& known);

}  // namespace lida
