// Sizes hhv accepts, one definition for every door (flags, study TOML keys): a grid or a thread count
// beyond them would only exhaust memory, so it is refused before anything is allocated.
#pragma once

#include <cstddef>

namespace hhv {

inline constexpr std::size_t kMaxGridPoints = 100000;  ///< points of one grid axis (DP, FRF, sweep axis)
inline constexpr int kMaxThreads = 4096;               ///< OpenMP threads of one process

}  // namespace hhv
