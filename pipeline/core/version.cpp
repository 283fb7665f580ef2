#include "pipeline/core/version.h"

#include "msk_git_describe.h"

namespace msk {
std::string GitDescribe() { return MSK_GIT_DESCRIBE; }
}  // namespace msk
