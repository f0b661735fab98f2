#pragma once

#include <lida/registry.hpp>

namespace lida::youbot {

// Registers `lida world probe` for youbot worlds (the world tool "youbot.probe"): the scripted
// reach, grasp and lift of each object mass, a table on stdout and, with --out DIR,
// DIR/probe.json, DIR/pose.png and DIR/lift_response.png (docs/youbot_world.md).
void add_probe_tool(Registry& registry);

}  // namespace lida::youbot
