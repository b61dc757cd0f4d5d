#!/usr/bin/env bash
# Runs a command in a fresh network namespace with only loopback, up and
# multicast-capable, so a scenario's LCM traffic stays inside it. Where
# namespaces are not allowed (not root, no unshare), runs it on the host, where
# the tests' LCM URLs (always ttl=0, a port per test) keep their traffic local.
set -u
if [[ ${TROUPE_NO_NETNS:-0} != 1 ]] && command -v unshare >/dev/null && command -v ip >/dev/null &&
   unshare -n true 2>/dev/null; then
  exec unshare -n bash -c 'ip link set lo up && ip link set lo multicast on &&
    ip route add 224.0.0.0/4 dev lo && exec "$@"' netns "$@"
fi
exec "$@"
