// Keeps the compiler busy for minutes: a constant expression of some 10^10 steps, which the
// compiler evaluates before it gives up.
#include "integrate.h"

namespace {

constexpr unsigned long long spin() {
    unsigned long long s = 0;
    for (unsigned long long i = 0; i < 200000; ++i)
        for (unsigned long long j = 0; j < 200000; ++j)
            s += i ^ j;
    return s;
}
static_assert(spin() != 1, "never decided in time");

} // namespace
