// Include before any Simbody header. Debian's Simbody 3.7 was built without
// NDEBUG; compiling a Simbody-including TU with NDEBUG changes object layouts
// and realizeTopology crashes at run time (docs/design.md §6). Fail at compile time.
#pragma once
#ifdef NDEBUG
#error "msk: NDEBUG must not be defined in a translation unit that includes Simbody (docs/design.md §6)"
#endif
#include <Simbody.h>
