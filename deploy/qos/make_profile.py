#!/usr/bin/env python3
"""Writes an aftc QoS profiles file for several hosts: the endpoint profiles of aftc_qos.xml
(unchanged), with the transport and discovery of one of three deployments.

  make_profile.py multicast        [--interface ADDR]...                 [-o FILE]
  make_profile.py discovery-server --server ADDR:PORT[,ADDR:PORT...]     [--interface ADDR]... [-o FILE]
  make_profile.py unicast-peers    --peers ADDR[,ADDR...]                 [--interface ADDR]... [-o FILE]

multicast: SIMPLE discovery over UDP multicast (the hosts share a multicast-capable network).
discovery-server: every aftc process is a CLIENT of the fast-discovery-server(s) given; server i
  of the list must be started with `fast-discovery-server -i i -l ADDR -p PORT`.
unicast-peers: SIMPLE discovery with no multicast at all: each process announces itself to the
  listed hosts (list every host of the deployment, the same list everywhere). Use this one with
  DDS Security (Fast DDS 2.9.1 cannot combine the Discovery Server with security).
--interface ADDR: use only the interface(s) with this address (default: every interface).
The participant profile keeps its name (aftc_participant), so every process selects the file
with --qos FILE and nothing else changes. Exit codes: 0 ok, 2 bad input."""
import argparse
import ipaddress
import re
import sys
from pathlib import Path

BASE = Path(__file__).resolve().parent / "aftc_qos.xml"
# GUID prefix of `fast-discovery-server -i N` (the same as ROS_DISCOVERY_SERVER uses).
SERVER_PREFIX = "44.53.{:02x}.5f.45.50.52.4f.53.49.4d.41"
# Initial peers: participant ids probed per peer host. One host may run several aftc processes
# plus short-lived supervisor commands; 2.9.1's default of 4 is too few.
MAX_INITIAL_PEERS_RANGE = 10


def fail(msg):
    print(f"make_profile.py: {msg}", file=sys.stderr)
    sys.exit(2)


def ipv4(text, what):
    try:
        return str(ipaddress.IPv4Address(text))
    except ValueError:
        fail(f"{what} '{text}' is not an IPv4 address")


def locator(address, port=None, indent="              "):
    p = f"<port>{port}</port>" if port is not None else ""
    return f"{indent}<locator><udpv4><address>{address}</address>{p}</udpv4></locator>\n"


def servers(text):
    out = []
    for item in text.split(","):
        m = re.fullmatch(r"([0-9.]+):([0-9]+)", item.strip())
        if not m or not 0 < int(m.group(2)) < 65536:
            fail(f"--server '{item}' must be ADDR:PORT")
        out.append((ipv4(m.group(1), "--server address"), int(m.group(2))))
    return out


def block(args):
    whitelist = "".join(f"<address>{ipv4(a, '--interface')}</address>" for a in args.interface)
    transport = (
        "    <transport_descriptors>\n      <transport_descriptor>\n"
        "        <transport_id>aftc_udp</transport_id>\n        <type>UDPv4</type>\n"
        + (f"        <interfaceWhiteList>{whitelist}</interfaceWhiteList>\n" if whitelist else "")
        + (f"        <maxInitialPeersRange>{MAX_INITIAL_PEERS_RANGE}</maxInitialPeersRange>\n" if args.mode == "unicast-peers" else "")
        + "      </transport_descriptor>\n    </transport_descriptors>\n"
    )
    discovery, extra = "", ""
    if args.mode == "discovery-server":
        if not args.server:
            fail("discovery-server needs --server ADDR:PORT")
        remote = ""
        for i, (addr, port) in enumerate(servers(args.server)):
            remote += (f'            <RemoteServer prefix="{SERVER_PREFIX.format(i)}">\n'
                       "              <metatrafficUnicastLocatorList>\n"
                       + locator(addr, port, "                ")
                       + "              </metatrafficUnicastLocatorList>\n            </RemoteServer>\n")
        discovery = ("            <discoveryProtocol>CLIENT</discoveryProtocol>\n"
                     f"            <discoveryServersList>\n{remote}            </discoveryServersList>\n")
    elif args.mode == "unicast-peers":
        if not args.peers:
            fail("unicast-peers needs --peers ADDR[,ADDR...]")
        peers = "".join(locator(ipv4(a.strip(), "--peers address"), None, "            ") for a in args.peers.split(","))
        # An empty locator here: default ports on every interface, and no multicast listener.
        extra = ("          <metatrafficUnicastLocatorList><locator/></metatrafficUnicastLocatorList>\n"
                 f"          <initialPeersList>\n{peers}          </initialPeersList>\n")
    return transport + f"""
    <participant profile_name="aftc_participant">
      <rtps>
        <!-- send buffers may grow (see aftc_qos.xml) -->
        <allocation>
          <send_buffers><preallocated_number>8</preallocated_number><dynamic>true</dynamic></send_buffers>
        </allocation>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>aftc_udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
{discovery}            <!-- 5 s: see aftc_qos.xml (a shorter lease can drop a stalled peer for good) -->
            <leaseDuration><sec>5</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
{extra}        </builtin>
      </rtps>
    </participant>
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["multicast", "discovery-server", "unicast-peers"])
    ap.add_argument("--server", help="discovery server(s) ADDR:PORT[,ADDR:PORT]")
    ap.add_argument("--peers", help="every host's address ADDR[,ADDR]")
    ap.add_argument("--interface", action="append", default=[], help="restrict to this interface address")
    ap.add_argument("--base", default=str(BASE), help="the single-host profiles file to start from")
    ap.add_argument("-o", "--out", help="output file (default: stdout)")
    args = ap.parse_args()
    try:
        base = Path(args.base).read_text()
    except OSError as e:
        fail(f"cannot read {args.base}: {e.strerror}")
    m = re.search(r"    <transport_descriptors>.*?</participant>\n", base, re.S)
    if not m:
        fail(f"{args.base}: no <transport_descriptors> ... </participant> block")
    what = [args.mode] + ([f"--server {args.server}"] if args.server else []) + (
        [f"--peers {args.peers}"] if args.peers else []) + [f"--interface {i}" for i in args.interface]
    header = (f"<!-- aftc QoS profiles, several hosts ({args.mode}): generated by deploy/qos/make_profile.py "
              f"{' '.join(what)}\n     from {Path(args.base).name}; edit the generator's arguments, not this file. -->\n")
    body = base[: m.start()] + block(args) + base[m.end():]
    body = re.sub(r"<!-- aftc QoS profiles, one host.*?-->\n", lambda _: header, body, count=1, flags=re.S)
    if args.out:
        Path(args.out).write_text(body)
    else:
        sys.stdout.write(body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
