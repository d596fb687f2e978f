// Makes the compiler read an endless file: its memory grows until something stops it.
#include "integrate.h"

#include "/dev/zero"
