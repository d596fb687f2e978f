// Argument parsing for the lab probes: "name=value" words after the command.
#pragma once

#include "runner/channel.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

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

/// The items (replicates, or inputs) this run computes, in this order: those listed by the
/// argument "pick=i,j,..." when it is present (the grader asking a fresh child again for a subset
/// of an earlier run's items), else every item 0 .. count-1. Item i is computed exactly as it is
/// in a run without "pick" (replicate i draws from mc::Rng(seed, i); input i is the i-th input),
/// so the answers must agree bit for bit. Throws on an index >= count.
inline std::vector<std::uint64_t> probePicks(const ProbeArgs& args, std::uint64_t count) {
    std::vector<std::uint64_t> picks;
    for (const std::string& a : args.args) {
        if (a.rfind("pick=", 0) != 0) continue;
        std::size_t at = 5;
        while (at < a.size()) {
            std::size_t end = a.find(',', at);
            if (end == std::string::npos) end = a.size();
            const std::uint64_t i = std::stoull(a.substr(at, end - at));
            if (i >= count)
                throw std::runtime_error("probe: pick " + std::to_string(i) +
                                         " >= " + std::to_string(count));
            picks.push_back(i);
            at = end + 1;
        }
        return picks;
    }
    picks.resize(count);
    for (std::uint64_t i = 0; i < count; ++i)
        picks[i] = i;
    return picks;
}

inline const std::string& probeCommand(const ProbeArgs& args) {
    if (args.args.empty()) throw std::runtime_error("probe: no command");
    return args.args.front();
}

} // namespace mc::grade
