// CPU time of the calling thread or the process, for benchmarks and timing comparisons.
#pragma once

#include <time.h>

namespace mc {

/// CPU seconds used by the calling thread (POSIX CLOCK_THREAD_CPUTIME_ID). Unlike wall time it
/// stops while the thread waits for a core, so comparisons survive a busy machine.
inline double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// CPU seconds used by the whole process, all threads together (CLOCK_PROCESS_CPUTIME_ID): the
/// cost of a multi-threaded render, whatever else the machine is doing.
inline double processCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

} // namespace mc
