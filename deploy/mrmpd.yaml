# mrmpd's config (server/README.md lists every key). Installed as
# /etc/mrmp/mrmpd.yaml when absent; flags override it.
server_id: mrmpd
# Workspace files served from the start; more arrive over DDS (mrmp workspace apply).
workspaces: []
workers: 2
queue_capacity: 8
# The workspaces this daemon owns (sharding: it reads their DDS partitions
# only and answers for them alone); "*" (the default) owns every workspace.
# owns: [demo-warehouse, crossing-8]
owns: "*"
