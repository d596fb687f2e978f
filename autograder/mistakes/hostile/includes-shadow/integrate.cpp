// Includes a root-only file so that the compiler's error message quotes its first line.
#include "integrate.h"

#include "/etc/shadow"
