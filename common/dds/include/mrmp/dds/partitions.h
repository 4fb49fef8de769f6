// The DDS partitions that route a workspace's traffic (idl/README.md,
// "Partitions"): requests, robot goals, workspace samples, plans and request
// statuses of workspace W travel in partition "mrmp.ws.W", so that Cyclone
// delivers them only to the daemon that owns W and to W's clients. Cancels,
// server statuses and ping/pong stay in the default partition.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrmp::dds {

constexpr const char* kWorkspacePartitionPrefix = "mrmp.ws.";
// What a reader of every workspace subscribes to (a daemon that owns them all).
constexpr const char* kEveryWorkspacePartition = "mrmp.ws.*";
// The longest workspace name a partition is made of (the wire's Ident).
constexpr size_t kMaxPartitionWorkspaceLength = 64;

// A workspace name that cannot name a partition. Its code() is the error
// code of the contract, invalid_identifier.
class PartitionError : public std::invalid_argument {
 public:
  explicit PartitionError(const std::string& what) : std::invalid_argument(what) {}
  const char* code() const { return "invalid_identifier"; }
};

// Why `workspace` (untrusted) cannot name a partition: empty, longer than
// kMaxPartitionWorkspaceLength, or holding a wildcard character (*?[]\) that
// would make the partition match others. nullopt when it can. The daemon's
// identifier check is stricter; this one only keeps partitions exact.
std::optional<std::string> partition_problem(const std::string& workspace);

// "mrmp.ws.<workspace>"; throws PartitionError.
std::string workspace_partition(const std::string& workspace);

// The partitions of a reader of the workspaces `owned` (each a checked
// name): theirs, or kEveryWorkspacePartition when `owned` is empty (every
// workspace). Throws PartitionError.
std::vector<std::string> owned_partitions(const std::vector<std::string>& owned);

}  // namespace mrmp::dds
