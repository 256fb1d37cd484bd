# Several "hosts" on one machine (sourced after lib.sh): network namespaces joined by veth pairs
# to a bridge in a namespace of its own, addresses 10.200.<NET_ID>.<host> only inside them.
# Needs root (CAP_NET_ADMIN); netns_require exits 77 (CTest SKIP_RETURN_CODE) with a clear
# message otherwise. Only namespaces this test made are deleted (in lib.sh's cleanup).
NS_PREFIX="aftc6-$$"
NETNS_MADE=()
NET_ID="${NET_ID:-6}"

netns_require() {
  if [ "$(id -u)" -ne 0 ]; then echo "SKIP: $(basename "$0") needs root (network namespaces)"; exit 77; fi
  command -v ip > /dev/null || { echo "SKIP: $(basename "$0") needs iproute2 (ip)"; exit 77; }
  ip netns add "$NS_PREFIX-probe" 2> /dev/null || { echo "SKIP: $(basename "$0"): 'ip netns add' is not permitted here"; exit 77; }
  ip netns del "$NS_PREFIX-probe"
}

netns_teardown() {
  local ns
  for ns in "${NETNS_MADE[@]:-}"; do [ -n "$ns" ] && ip netns del "$ns" 2> /dev/null || true; done
  NETNS_MADE=()
}
extra_cleanup() { netns_teardown; }

# netns_setup N: hosts 1..N (namespace $NS_PREFIX-hI, address host_addr I, host name aftc-hI).
netns_setup() {
  local n="$1" i br="$NS_PREFIX-br"
  ip netns add "$br"; NETNS_MADE+=("$br")
  ip -n "$br" link add name br0 type bridge
  ip -n "$br" link set br0 up
  ip -n "$br" link set lo up
  for i in $(seq "$n"); do
    local ns="$NS_PREFIX-h$i"
    ip netns add "$ns"; NETNS_MADE+=("$ns")
    # created inside the namespaces: the names never meet the root namespace's interfaces
    ip link add name eth0 netns "$ns" type veth peer name "v$i" netns "$br"
    ip -n "$br" link set "v$i" master br0 up
    ip -n "$ns" addr add "$(host_addr "$i")/24" dev eth0
    ip -n "$ns" link set lo up
    ip -n "$ns" link set eth0 up
  done
  # Fast DDS must see the link up before a participant starts (NOTES.md): wait for it.
  for i in $(seq "$n"); do
    for _ in $(seq 100); do ip -n "$NS_PREFIX-h$i" -br link show eth0 | grep -q ' UP ' && break; sleep 0.05; done
    ip -n "$NS_PREFIX-h$i" -br link show eth0 | grep -q ' UP ' || fail "eth0 of host $i not up"
  done
}

host_addr() { echo "10.200.$NET_ID.$1"; }

# on_host I: sets RUN_PREFIX so that `start` runs on host I (own network namespace and host name).
on_host() {
  RUN_PREFIX=(ip netns exec "$NS_PREFIX-h$1" unshare --uts sh -c 'hostname "$0" && exec "$@"' "aftc-h$1")
}
# run_on I CMD...: runs a command on host I in the foreground.
run_on() {
  local i="$1"; shift
  ip netns exec "$NS_PREFIX-h$i" unshare --uts sh -c 'hostname "$0" && exec "$@"' "aftc-h$i" "$@"
}
