#include "design/mpi_context.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

#ifdef HHV_HAVE_MPI
#include <mpi.h>
#endif

// Every call goes through the PMPI_ profiling names: Ipopt pulls in sequential MUMPS, whose
// libmumps_common_seq/libdmumps_seq export stub MPI_* functions (MPI_Comm_rank always 0, ...)
// that the dynamic linker may bind instead of OpenMPI's; PMPI_* exist only in libmpi.

namespace hhv::design {
namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

}  // namespace

bool MpiContext::built_with_mpi() {
#ifdef HHV_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool MpiContext::launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

MpiContext::MpiContext() {
  if (!launched_by_mpirun()) return;
#ifdef HHV_HAVE_MPI
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  local_size_ = std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE", env_int("MPI_LOCALNRANKS", 1)));
#else
  const int n = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1));
  HHV_THROW_UNLESS(n <= 1, "launched by mpirun with " + std::to_string(n) +
                               " ranks, but this hhv was built without MPI (install libopenmpi-dev and rebuild)");
#endif
}

MpiContext::~MpiContext() {
#ifdef HHV_HAVE_MPI
  if (active_) PMPI_Finalize();
#endif
}

void MpiContext::broadcast(std::vector<double>& v) const {
#ifdef HHV_HAVE_MPI
  if (!active_) return;
  long long n = static_cast<long long>(v.size());
  PMPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  v.resize(static_cast<std::size_t>(n));
  if (n > 0) PMPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
#else
  (void)v;
#endif
}

void MpiContext::send_to_root(const std::vector<double>& v) const {
#ifdef HHV_HAVE_MPI
  if (active_) PMPI_Send(v.data(), static_cast<int>(v.size()), MPI_DOUBLE, 0, 1, MPI_COMM_WORLD);
#else
  (void)v;
#endif
}

bool MpiContext::try_receive(std::vector<double>& v) const {
#ifdef HHV_HAVE_MPI
  if (!active_) return false;
  int flag = 0;
  MPI_Status st;
  PMPI_Iprobe(MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  PMPI_Get_count(&st, MPI_DOUBLE, &count);
  v.resize(static_cast<std::size_t>(count));
  PMPI_Recv(v.data(), count, MPI_DOUBLE, st.MPI_SOURCE, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
#else
  (void)v;
  return false;
#endif
}

void MpiContext::barrier() const {
#ifdef HHV_HAVE_MPI
  if (active_) PMPI_Barrier(MPI_COMM_WORLD);
#endif
}

void MpiContext::abort(int code) const {
#ifdef HHV_HAVE_MPI
  if (active_) PMPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::_Exit(code);
}

}  // namespace hhv::design
