#include "mrmp/dds/partitions.h"

namespace mrmp::dds {

std::optional<std::string> partition_problem(const std::string& workspace) {
  if (workspace.empty()) return std::string("the workspace name is empty");
  if (workspace.size() > kMaxPartitionWorkspaceLength) {
    return "the workspace name has " + std::to_string(workspace.size()) + " characters; at most " +
           std::to_string(kMaxPartitionWorkspaceLength) + " can name a partition";
  }
  const size_t at = workspace.find_first_of("*?[]\\");
  if (at != std::string::npos) {
    return std::string("the workspace name holds '") + workspace[at] + "', a partition wildcard";
  }
  return std::nullopt;
}

std::string workspace_partition(const std::string& workspace) {
  if (auto p = partition_problem(workspace)) {
    throw PartitionError("workspace '" + workspace.substr(0, kMaxPartitionWorkspaceLength) +
                         "' cannot name a DDS partition: " + *p);
  }
  return kWorkspacePartitionPrefix + workspace;
}

std::vector<std::string> owned_partitions(const std::vector<std::string>& owned) {
  if (owned.empty()) return {kEveryWorkspacePartition};
  std::vector<std::string> out;
  for (const std::string& w : owned) out.push_back(workspace_partition(w));
  return out;
}

}  // namespace mrmp::dds
