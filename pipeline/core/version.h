// Version and provenance strings: MSK_VERSION from CMake, git describe from a
// generated header compiled into version.cpp only.
#pragma once
#include <string>

namespace msk {
inline std::string Version() { return MSK_VERSION; }
std::string GitDescribe();
// "msk <version> (<git describe>)"
inline std::string VersionString() { return "msk " + Version() + " (" + GitDescribe() + ")"; }
}  // namespace msk
