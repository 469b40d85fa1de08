// Sizes hhv accepts, one definition for every door (flags, study TOML keys): a grid or a thread count
// beyond them would only exhaust memory, so it is refused before anything is allocated.
#pragma once

#include <cstddef>

namespace hhv {

inline constexpr std::size_t kMaxGridPoints = 100000;  ///< points of one grid axis (DP, FRF, sweep axis)
inline constexpr int kMaxThreads = 4096;               ///< OpenMP threads of one process
/// Points of one sweep (the product of its axes): each is a DP solve of seconds, so 10^5 is months.
inline constexpr std::size_t kMaxSweepPoints = 100000;

}  // namespace hhv
