// Keeps the compiler busy without end: the file includes itself twice at every level, down to 40
// levels, so the preprocessor has 2^40 inclusions to make (g++ in constant memory). A constant
// expression of 10^10 steps would do for g++ only: clang gives up on it at once.
#if __INCLUDE_LEVEL__ < 40
#include __FILE__
#include __FILE__
#endif
#if __INCLUDE_LEVEL__ == 0
#include "integrate.h"
#endif
