#define CATCH_CONFIG_MAIN
#include "mclab_catch.h"
