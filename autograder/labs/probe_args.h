// Argument parsing for the lab probes: "name=value" words after the command.
#pragma once

#include "runner/channel.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <time.h>

namespace mc::grade {

/// The value of `key=...` among the probe's arguments, as a whole number. Throws when absent.
inline std::uint64_t probeArg(const ProbeArgs& args, const std::string& key) {
    for (const std::string& a : args.args)
        if (a.rfind(key + "=", 0) == 0) return std::stoull(a.substr(key.size() + 1));
    throw std::runtime_error("probe: missing argument " + key);
}

inline const std::string& probeCommand(const ProbeArgs& args) {
    if (args.args.empty()) throw std::runtime_error("probe: no command");
    return args.args.front();
}

/// CPU time of the calling thread, in seconds: unlike wall time, it does not count the time the
/// probe waited while another process had the core, so timing comparisons survive a busy machine.
inline double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

} // namespace mc::grade
