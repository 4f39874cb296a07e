#pragma once
// MPI for campaigns across machines (DESIGN.md: "campaigns spread their virtual tests over
// ranks; rank 0 owns the store"). MPI is initialised only when the process was started by an MPI
// launcher (mpirun sets OMPI_COMM_WORLD_SIZE / PMI_SIZE); a plain start is one rank without MPI.
#include <vector>

namespace bpmcal::calib {

class MpiContext {
public:
  MpiContext();   // initialises MPI when launched by mpirun
  ~MpiContext();  // finalises it
  MpiContext(const MpiContext&) = delete;
  MpiContext& operator=(const MpiContext&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Every rank contributes `mine`; every rank receives the concatenation in rank order.
  std::vector<double> all_gather(const std::vector<double>& mine) const;
  // Rank 0's `data` (resized on the others) reaches every rank.
  void broadcast(std::vector<double>& data) const;
  // An exception on one rank must stop all of them: a collective "anyone failed?".
  bool any(bool mine) const;

private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace bpmcal::calib
