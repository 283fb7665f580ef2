// Version and provenance strings baked in at configure time (CMakeLists.txt).
#pragma once
#include <string>

namespace msk {
inline std::string Version() { return MSK_VERSION; }
inline std::string GitDescribe() { return MSK_GIT_DESCRIBE; }
// "msk <version> (<git describe>)"
inline std::string VersionString() { return "msk " + Version() + " (" + GitDescribe() + ")"; }
}  // namespace msk
