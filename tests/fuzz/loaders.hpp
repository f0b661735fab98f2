#pragma once

// What the fuzz targets feed their bytes to: the text entry points of the loaders that
// `lida validate` (an agent file), `lida experiment` and `lida sweep` read and check a file
// with (parse_agent_config, parse_experiment, parse_sweep), so that nothing but the input's
// text is read. A configuration error is the expected answer to bad bytes; any other
// exception escapes (and ends the fuzzer with a report), as does a crash or a sanitizer report.

#include <cstddef>
#include <cstdint>

namespace lida::fuzz {

enum class Loader { kAgent, kExperiment, kSweep };

void load(Loader loader, const std::uint8_t* data, std::size_t size);

}  // namespace lida::fuzz
