// Argument parsing for the lab probes: "name=value" words after the command.
#pragma once

#include "mc/cpu_time.h"
#include "runner/channel.h"

#include <cstdint>
#include <stdexcept>
#include <string>
namespace mc::grade {

/// The value of `key=...` among the probe's arguments, as a whole number. Throws when absent.
inline std::uint64_t probeArg(const ProbeArgs& args, const std::string& key) {
    for (const std::string& a : args.args)
        if (a.rfind(key + "=", 0) == 0) return std::stoull(a.substr(key.size() + 1));
    throw std::runtime_error("probe: missing argument " + key);
}

/// The value of `key=...` among the probe's arguments, as text. Throws when absent.
inline std::string probeText(const ProbeArgs& args, const std::string& key) {
    for (const std::string& a : args.args)
        if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
    throw std::runtime_error("probe: missing argument " + key);
}

inline const std::string& probeCommand(const ProbeArgs& args) {
    if (args.args.empty()) throw std::runtime_error("probe: no command");
    return args.args.front();
}

} // namespace mc::grade
