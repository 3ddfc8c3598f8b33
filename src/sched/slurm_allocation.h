#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sched {

// A node of the Slurm allocation this process runs in, and the CPUs the allocation has on it.
struct SlurmNode {
  std::string name;
  int cpus = 1;
};

// SLURM_JOB_CPUS_PER_NODE's form, "16(x2),8": one count per node, in node order. Throws
// drumix::Error (input) naming the text when it is not of that form.
std::vector<int> parse_cpus_per_node(std::string_view text);

// The allocation's nodes (SLURM_JOB_NODELIST, expanded by `scontrol show hostnames`) and their
// CPUs (SLURM_JOB_CPUS_PER_NODE). Throws drumix::Error (usage) outside an allocation, naming
// what is missing.
std::vector<SlurmNode> slurm_allocation();

}  // namespace sched
