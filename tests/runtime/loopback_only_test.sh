#!/usr/bin/env bash
# Packet-capture check of the network rule: inside a private network namespace with a veth
# pair (192.0.2.0/24, TEST-NET-1, exists only in this namespace), a talker/listener pair on
# the runtime's default transport must send nothing on the veth; as a positive control, a
# participant on Fast DDS's own defaults must be seen there (multicast discovery).
# usage: loopback_only_test.sh BIN_DIR
set -euo pipefail
bin="${1:?usage: loopback_only_test.sh BIN_DIR}"
if [[ "${HYFCQ_LEAK_INSIDE:-0}" != "1" ]]; then
  flags=(-n); [[ $(id -u) -ne 0 ]] && flags=(-r -n)
  exec unshare "${flags[@]}" -- env HYFCQ_LEAK_INSIDE=1 "$0" "$@"
fi
ip link set lo up
ip link add hyv0 type veth peer name hyv1
ip addr add 192.0.2.1/24 dev hyv0
ip link set hyv0 up
ip link set hyv1 up
ip route add 224.0.0.0/4 dev hyv0 2>/dev/null || true
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

capture() {  # capture NAME SECONDS COMMAND...
  local name=$1 seconds=$2; shift 2
  tcpdump -i hyv0 -n -U -w "$tmp/$name.pcap" >/dev/null 2>"$tmp/$name.tcpdump.log" &
  local dump=$!
  sleep 1
  "$@" >"$tmp/$name.log" 2>&1 || true
  sleep 0.5
  kill -INT $dump; wait $dump 2>/dev/null || true
  tcpdump -n -r "$tmp/$name.pcap" 2>/dev/null | { grep -v 'ICMP6' || true; } | wc -l
}

export HYFCQ_DOMAIN_ID=${HYFCQ_DOMAIN_ID:-3}
# Ours first: the control's multicast leave reports would otherwise spill into our capture.
ours=$(capture ours 4 sh -c "\"$bin/hyfcq-listener\" --duration 4 & \"$bin/hyfcq-talker\" --duration 4; wait")
control=$(capture control 3 timeout 4 "$bin/hyfcq-talker" --unsafe-fastdds-default-transport --duration 3)
echo "IPv4 packets on the veth: Fast DDS defaults (control): $control, hyfcq default transport: $ours"
if [[ "$control" -eq 0 ]]; then
  echo "FAIL: the positive control saw no packets; the capture does not work"
  exit 1
fi
if [[ "$ours" -ne 0 ]]; then
  echo "FAIL: the runtime's default transport sent packets off loopback:"
  tcpdump -n -r "$tmp/ours.pcap" 2>/dev/null | head -20
  exit 1
fi
echo "PASS: nothing left loopback"
