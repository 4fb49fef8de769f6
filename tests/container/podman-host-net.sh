#!/usr/bin/env bash
# podman, for podman-compose --podman-path: Debian 12's podman-compose 1.0.3
# adds `--net <project>_default --network-alias <service>` to every `podman
# run`, also for a service with `network_mode: host`, and podman refuses the
# two together. This drops those options when `--network host` is given;
# everything else goes to podman unchanged. (docker compose needs no wrapper.)
args=("$@")
host=0
for ((i = 0; i < ${#args[@]}; i++)); do
  if [ "${args[$i]}" = "--network" ] && [ "${args[$((i + 1))]:-}" = "host" ]; then host=1; fi
done
if [ "$host" = 0 ]; then exec podman "$@"; fi
out=()
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --net | --network-alias) i=$((i + 1)) ;;
    *) out+=("${args[$i]}") ;;
  esac
done
exec podman "${out[@]}"
