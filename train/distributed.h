// Data-parallel training on PyTorch's own distributed engine (c10d): ProcessGroupGloo on the
// CPU, NCCL where the LibTorch build has CUDA. Configured by RANK, WORLD_SIZE, MASTER_ADDR
// and MASTER_PORT, as torchrun sets them.
#pragma once

#include <ATen/core/Tensor.h>

#include <memory>
#include <vector>

namespace sa {

class Distributed {
 public:
  // One process (rank 0 of 1) when WORLD_SIZE is unset or 1; otherwise joins the group
  // through a TCP store at MASTER_ADDR:MASTER_PORT. Throws InputError for bad variables.
  static Distributed from_environment(bool cuda);
  Distributed();
  ~Distributed();
  Distributed(Distributed&&) noexcept;
  Distributed& operator=(Distributed&&) noexcept;

  int rank() const { return rank_; }
  int world() const { return world_; }
  bool main() const { return rank_ == 0; }

  // Averages the tensors over all ranks in place (one flattened all-reduce).
  void average(const std::vector<at::Tensor>& tensors);
  void barrier();

 private:
  struct Group;
  int rank_ = 0, world_ = 1;
  std::unique_ptr<Group> group_;
};

// Whether this build can run more than one process (c10d with Gloo or NCCL).
bool distributed_available();

}  // namespace sa
