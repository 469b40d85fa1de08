// A run's memory is checked from its sizes against what the machine gives the process.
#include "core/memory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "core/error.hpp"

namespace hhv {
namespace {

TEST(Memory, UsableMemoryIsAtMostThePhysicalMemory) {
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  EXPECT_GT(usable_memory_bytes(), 64.0 * 1024 * 1024);
  EXPECT_LE(usable_memory_bytes(), physical);
}

TEST(Memory, ARunBeyondTheMachineIsRefusedNamingWhatItNeeds) {
  EXPECT_NO_THROW(require_memory(1e6, "a small run"));
  try {
    require_memory(2.5 * 1024.0 * 1024 * 1024 * 1024 * 1024, "a huge run");  // 2.5 PiB
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("a huge run needs 2.62e+06 GiB, more than the ", 0), 0u) << m;
    EXPECT_NE(m.find(" GiB this machine gives the process"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace hhv
