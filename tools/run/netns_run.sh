#!/usr/bin/env bash
# netns_run.sh CMD [ARGS...]: run CMD in a private network namespace whose only
# interface is a multicast-capable loopback, so LCM's UDP multicast can never
# leave the machine (the default route would otherwise send 239.x out of eth0)
# and two runs in two namespaces cannot hear each other. Needs no root
# (unshare -r maps the caller to root inside a new user namespace).
#
# Opting out (e.g. to watch a run from a viewer on another machine): run the
# two programs directly, without this script, with a URL whose ttl reaches
# that machine, e.g. --lcm-url 'udpm://239.255.76.67:7667?ttl=1', on a host
# with a multicast route.
set -euo pipefail
if [ $# -eq 0 ]; then
    echo "usage: $0 CMD [ARGS...]" >&2
    exit 2
fi
if [ "${CABLEMGR_IN_NETNS:-}" = 1 ]; then
    exec "$@"
fi
command -v unshare >/dev/null || { echo "netns_run: unshare not found (util-linux)" >&2; exit 1; }
command -v ip >/dev/null || { echo "netns_run: ip not found (install iproute2)" >&2; exit 1; }
if ! unshare -rn true 2>/dev/null; then
    echo "netns_run: cannot create a private network namespace (unshare -rn failed;" \
        "are unprivileged user namespaces disabled? kernel.unprivileged_userns_clone)" >&2
    exit 1
fi
exec unshare -rn bash -c '
set -e
ip link set lo up
ip link set lo multicast on
ip route replace 224.0.0.0/4 dev lo
export CABLEMGR_IN_NETNS=1
exec "$@"' netns_run "$@"
