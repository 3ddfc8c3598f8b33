#include "sched/slurm_allocation.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/error.h"

namespace sched {

namespace {

int parse_count(std::string_view text, std::string_view whole) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 1) {
    throw drumix::Error("SLURM_JOB_CPUS_PER_NODE",
                        fmt::format("'{}' is not a list of CPU counts like 16(x2),8", whole),
                        drumix::Error::Kind::kInput);
  }
  return value;
}

}  // namespace

std::vector<int> parse_cpus_per_node(std::string_view text) {
  std::vector<int> cpus;
  std::string_view rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    int repeat = 1;
    if (const std::size_t open = item.find("(x"); open != std::string_view::npos) {
      if (item.back() != ')') parse_count("", text);  // throws
      repeat = parse_count(item.substr(open + 2, item.size() - open - 3), text);
      item = item.substr(0, open);
    }
    const int count = parse_count(item, text);
    cpus.insert(cpus.end(), static_cast<std::size_t>(repeat), count);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return cpus;
}

std::vector<SlurmNode> slurm_allocation() {
  const char* list = std::getenv("SLURM_JOB_NODELIST");
  const char* cpus_text = std::getenv("SLURM_JOB_CPUS_PER_NODE");
  if (list == nullptr || cpus_text == nullptr) {
    throw drumix::Error("drumix run --launcher srun",
                        "not inside a Slurm allocation (SLURM_JOB_NODELIST and "
                        "SLURM_JOB_CPUS_PER_NODE are not set): run it from an sbatch script or "
                        "salloc (scripts/slurm/drumix-srun.sbatch)",
                        drumix::Error::Kind::kInput);
  }
  const std::vector<int> cpus = parse_cpus_per_node(cpus_text);
  // The node names, one a line; the list's compressed form ("node[01-04]") is Slurm's to expand.
  const std::string command = fmt::format("scontrol show hostnames '{}'", list);
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  std::vector<SlurmNode> nodes;
  if (pipe) {
    char line[1024];
    while (std::fgets(line, sizeof line, pipe.get()) != nullptr) {
      std::string name(line);
      while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
      if (!name.empty()) nodes.push_back({name, 1});
    }
  }
  if (nodes.empty() || nodes.size() != cpus.size()) {
    throw drumix::Error(
        "SLURM_JOB_NODELIST",
        fmt::format("`{}` gave {} node name(s) for the {} CPU count(s) of SLURM_JOB_CPUS_PER_NODE "
                    "'{}'",
                    command, nodes.size(), cpus.size(), cpus_text),
        drumix::Error::Kind::kInput);
  }
  for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k].cpus = cpus[k];
  return nodes;
}

}  // namespace sched
