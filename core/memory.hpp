// The memory a run may have, checked from its sizes before it allocates (issue 19, "one set of
// bounds"): a run beyond the machine is refused naming what it would need, instead of failing with
// bad_alloc after minutes or being killed by the kernel.
#pragma once

#include <string>

namespace hhv {

/// Bytes this process may use: the machine's physical memory, or less where the address-space
/// limit (ulimit -v) or the cgroup's memory limit (cgroup v2 memory.max) says so.
double usable_memory_bytes();

/// @throws InputError "WHAT needs X GiB, more than the Y GiB this machine gives the process" when
/// bytes exceed usable_memory_bytes() (a double: a product of sizes may not fit in size_t).
void require_memory(double bytes, const std::string& what);

}  // namespace hhv
