// Catch2 2's main(), for every test program of the tree (Catch2 3 brings its own; see the
// top-level CMakeLists.txt).
#define CATCH_CONFIG_MAIN
#include "mclab_catch.h"
