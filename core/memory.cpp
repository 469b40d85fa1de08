#include "core/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv {
namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

// cgroup v2: "max" or a number of bytes; absent outside a container.
double cgroup_limit_bytes() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string s;
  if (!(in >> s) || s == "max") return 0.0;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return 0.0;
  }
}

}  // namespace

double usable_memory_bytes() {
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    bytes = std::min(bytes, static_cast<double>(as.rlim_cur));
  if (const double cg = cgroup_limit_bytes(); cg > 0.0) bytes = std::min(bytes, cg);
  return bytes;
}

void require_memory(double bytes, const std::string& what) {
  const double usable = usable_memory_bytes();
  HHV_THROW_UNLESS(bytes <= usable, what + " needs " + format_number(bytes / kGiB, 3) + " GiB, more than the " +
                                        format_number(usable / kGiB, 3) + " GiB this machine gives the process");
}

}  // namespace hhv
