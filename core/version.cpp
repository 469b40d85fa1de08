// HHV_VERSION is a compile definition of this file alone (core/CMakeLists.txt), so that no header
// of the installed package depends on it.
#include "core/version.hpp"

namespace hhv {

const char* const kToolVersion = HHV_VERSION;

}  // namespace hhv
