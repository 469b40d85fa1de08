// MPI for sweeps across machines, optional at build time (HHV_HAVE_MPI when CMake finds MPI) and
// at run time: MPI_Init is called only when the process was launched by mpirun/mpiexec (OpenMPI's
// OMPI_COMM_WORLD_SIZE, or PMI_SIZE / PMIX_RANK of other launchers), so the same binary runs as a
// plain program without MPI (and sanitizer builds never see OpenMPI's allocations at MPI_Init).
// Only the thread that constructed the context calls MPI (MPI_THREAD_FUNNELED).
#pragma once

#include <vector>

namespace hhv::design {

class MpiContext {
 public:
  /// Initializes MPI when launched by mpirun. @throws InputError when launched by mpirun with
  /// more than one rank but built without MPI (every rank would run the whole sweep).
  MpiContext();
  ~MpiContext();  ///< MPI_Finalize
  MpiContext(const MpiContext&) = delete;
  MpiContext& operator=(const MpiContext&) = delete;

  static bool built_with_mpi();
  static bool launched_by_mpirun();

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this machine (OMPI_COMM_WORLD_LOCAL_SIZE; 1 without MPI): cores are shared by them.
  int local_size() const { return local_size_; }

  /// Rank 0's vector to every rank (resized on the others).
  void broadcast(std::vector<double>& v) const;
  /// One message of doubles to rank 0.
  void send_to_root(const std::vector<double>& v) const;
  /// Rank 0: receives one pending message if there is one (non-blocking).
  bool try_receive(std::vector<double>& v) const;
  void barrier() const;
  /// MPI_Abort (never returns).
  [[noreturn]] void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace hhv::design
