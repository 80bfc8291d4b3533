#!/usr/bin/env python3
"""The Fast DDS profiles of a deployment on several hosts (docs/MULTIHOST.md), one per role:

  unicast-peer.xml.in   every service, discovery by unicast initial peers (the hosts' addresses)
  ds-client.xml.in      every service, discovery through a primary and a backup Fast DDS
                        Discovery Server (`fastdds discovery`); the client lists both
  ds-primary.xml.in     the primary discovery server (server id 0)
  ds-backup.xml.in      the backup discovery server (server id 1)

They are templates: Fast DDS 2.9.1 does not expand environment variables in XML (an address
`${VAR}` is taken literally and refused: docs/MULTIHOST.md), and each host's address differs,
so `render` writes a host's file from a template at deploy (or test) time. Each template is
GENERATED from deploy/profiles/localhost.xml: the participant's discovery timing of it, a UDPv4
transport whitelisted to the host's own address (no loopback, no shared memory, data sharing
off: hosts share no /dev/shm), no multicast locator anywhere, and the QoS profiles of
localhost.xml under the same names (copied as deploy/docker/compose-profile.py copies them).

  multihost-profile.py                write the four templates (after a change of localhost.xml)
  multihost-profile.py --check        exit 1 if a template is not up to date (ctest
                                      multihost_profiles_current)
  multihost-profile.py render ROLE --host ADDR [--peers ADDR,...] [--primary ADDR]
                      [--backup ADDR] [--port P] --out FILE
      ROLE unicast-peer: --peers, every host's address (this host's too: its own services
                         find each other through it)
      ROLE ds-client:    --primary and --backup, the servers' addresses
      ROLE ds-primary, ds-backup: the server's own address is --host
      --port             the discovery servers' UDP port (default 11811)
"""
import argparse
import importlib.util
import ipaddress
import pathlib
import re
import sys
import xml.etree.ElementTree

HERE = pathlib.Path(__file__).resolve().parent
PROFILES = HERE.parent
ROLES = ("unicast-peer", "ds-client", "ds-primary", "ds-backup")
# The GUID prefixes of `fastdds discovery -i 0` and `-i 1` (Fast DDS 2.9.1 needs the prefix in
# a client's server list; the tool derives it from the server id: 44.53.<id>.5f.45.50.52.4f.53.49.4d.41).
SERVER_PREFIX = {0: "44.53.00.5f.45.50.52.4f.53.49.4d.41", 1: "44.53.01.5f.45.50.52.4f.53.49.4d.41"}


def compose_module():
    """deploy/docker/compose-profile.py, whose QoS extraction every generated profile shares."""
    path = PROFILES.parent / "docker" / "compose-profile.py"
    spec = importlib.util.spec_from_file_location("compose_profile", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def qos_part(localhost: str) -> str:
    """The QoS profiles of localhost.xml (data sharing off), through </dds>."""
    m = compose_module()
    return m.compose_profile(localhost)[len(m.HEAD):]


def discovery_timing(localhost: str) -> str:
    """The lease and announcement settings of localhost.xml's nadc_participant."""
    p = re.search(r'<participant profile_name="nadc_participant">(.*?)</participant>', localhost, re.S)
    d = p and re.search(r"<discovery_config>\n(.*?)\n\s*</discovery_config>", p.group(1), re.S)
    if not d:
        sys.exit("multihost-profile: no <discovery_config> in nadc_participant of localhost.xml")
    return d.group(1)


def locator(address: str, port: str = "") -> str:
    port_xml = f"<port>{port}</port>" if port else ""
    return f"<locator><udpv4><address>{address}</address>{port_xml}</udpv4></locator>"


def remote_server(server_id: int, address: str) -> str:
    return (f'              <RemoteServer prefix="{SERVER_PREFIX[server_id]}">\n'
            f"                <metatrafficUnicastLocatorList>\n"
            f"                  {locator(address, '@DS_PORT@')}\n"
            f"                </metatrafficUnicastLocatorList>\n"
            f"              </RemoteServer>\n")


def participant_xml(profile: str, name: str, prefix: str, discovery: str, metatraffic: str,
                    peers: str) -> str:
    """A participant profile on the host transport: its discovery_config, its unicast
    metatraffic locator, and what follows them in <builtin> (the initial peers)."""
    return f"""    <participant profile_name="{profile}">
      <rtps>
        <name>{name}</name>
{prefix}        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>nadc_udp_host</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
{discovery}          </discovery_config>
          <metatrafficUnicastLocatorList>
            {metatraffic}
          </metatrafficUnicastLocatorList>
{peers}        </builtin>
      </rtps>
    </participant>
"""


ROLE_TEXT = {
    "unicast-peer": "every service of a host; discovery: SPDP by unicast to the initial peers "
                    "(@PEERS@: every host's address), no multicast",
    "ds-client": "every service of a host; discovery: CLIENT of the primary (@PRIMARY_ADDRESS@) "
                 "and the backup (@BACKUP_ADDRESS@) discovery servers, on port @DS_PORT@",
    "ds-primary": "the primary discovery server: fastdds discovery -i 0 -x nadc_discovery_server@FILE",
    "ds-backup": "the backup discovery server: fastdds discovery -i 1 -x nadc_discovery_server@FILE",
}


def template(role: str, localhost: str) -> str:
    timing = discovery_timing(localhost)
    head = f"""<?xml version="1.0" encoding="UTF-8" ?>
<!--
  nadc Fast DDS profile for a deployment on several hosts, role {role}:
  {ROLE_TEXT[role]}.
  GENERATED by deploy/profiles/multihost/multihost-profile.py from localhost.xml: edit the QoS
  there. A TEMPLATE: `multihost-profile.py render {role}` with the host's address writes a host's file
  (@HOST_ADDRESS@: the host's own address; Fast DDS 2.9.1 expands no variable in XML).
  - builtin transports off; one user transport: UDPv4 whitelisted to the host's own address,
    with localhost.xml's socket buffers and datagrams that fit an MTU of 1500 (no IP fragments).
    No loopback: the services of one host reach each other at that address (the kernel
    delivers it locally, it never reaches the wire). No shared memory, data sharing off.
  - no multicast: every locator is unicast (an empty multicast list stops Fast DDS adding
    239.255.0.1); discovery timing as localhost.xml.
  - the participant profile "nadc_participant" (or "nadc_discovery_server") and the QoS
    profiles of localhost.xml under the same names. docs/MULTIHOST.md
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nadc_udp_host</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>10</maxInitialPeersRange>
{compose_module().network_transport()}        <interfaceWhiteList>
          <address>@HOST_ADDRESS@</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

"""
    if "--" in head[head.find("<!--") + 4:head.find("-->")]:
        sys.exit("multihost-profile: a comment of the template holds '--' (not XML)")
    if role in ("ds-primary", "ds-backup"):
        sid = 0 if role == "ds-primary" else 1
        participant = participant_xml(
            "nadc_discovery_server", f"nadc discovery server {sid}",
            f"        <prefix>{SERVER_PREFIX[sid]}</prefix>\n",
            "            <discoveryProtocol>SERVER</discoveryProtocol>\n" + timing + "\n",
            locator("@HOST_ADDRESS@", "@DS_PORT@"), "")
    elif role == "unicast-peer":
        participant = participant_xml(
            "nadc_participant", "nadc", "", f"{timing}\n", locator("@HOST_ADDRESS@"),
            "          <initialPeersList>\n@PEERS@\n          </initialPeersList>\n")
    else:
        participant = participant_xml(
            "nadc_participant", "nadc", "",
            "            <discoveryProtocol>CLIENT</discoveryProtocol>\n"
            "            <discoveryServersList>\n"
            + remote_server(0, "@PRIMARY_ADDRESS@") + remote_server(1, "@BACKUP_ADDRESS@")
            + "            </discoveryServersList>\n" + timing + "\n",
            locator("@HOST_ADDRESS@"), "")
    return head + participant + qos_part(localhost)


def address(text: str, what: str) -> str:
    try:
        a = ipaddress.IPv4Address(text)
    except ValueError:
        sys.exit(f"multihost-profile: {what}: '{text}' is not an IPv4 address")
    if a.is_multicast or a.is_unspecified or a.is_loopback or str(a).endswith(".255"):
        sys.exit(f"multihost-profile: {what}: {a} is not a host's unicast address")
    return str(a)


def render(argv) -> int:
    ap = argparse.ArgumentParser(prog="multihost-profile.py render")
    ap.add_argument("role", choices=ROLES)
    ap.add_argument("--host", required=True)
    ap.add_argument("--peers", default="")
    ap.add_argument("--primary", default="")
    ap.add_argument("--backup", default="")
    ap.add_argument("--port", type=int, default=11811)
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    text = (HERE / f"{a.role}.xml.in").read_text(encoding="utf-8")
    values = {"@HOST_ADDRESS@": address(a.host, "--host"), "@DS_PORT@": str(a.port)}
    if not 1024 <= a.port <= 65535:
        sys.exit(f"multihost-profile: --port {a.port}: expected 1024..65535")
    if a.role == "unicast-peer":
        peers = [address(p, "--peers") for p in a.peers.split(",") if p]
        if not peers:
            sys.exit("multihost-profile: unicast-peer needs --peers ADDR,... (every host's address)")
        if values["@HOST_ADDRESS@"] not in peers:
            sys.exit("multihost-profile: --peers must list this host's own address too "
                     "(its services find each other through it)")
        values["@PEERS@"] = "\n".join("            " + locator(p) for p in peers)
    elif a.role == "ds-client":
        if not a.primary or not a.backup:
            sys.exit("multihost-profile: ds-client needs --primary ADDR and --backup ADDR")
        values["@PRIMARY_ADDRESS@"] = address(a.primary, "--primary")
        values["@BACKUP_ADDRESS@"] = address(a.backup, "--backup")
    for key, value in values.items():
        text = text.replace(key, value)
    left = re.search(r"@[A-Z_]+@", text)
    if left:
        sys.exit(f"multihost-profile: {left.group(0)} left in {a.role}: a missing option")
    try:
        xml.etree.ElementTree.fromstring(text.encode("utf-8"))
    except xml.etree.ElementTree.ParseError as e:
        sys.exit(f"multihost-profile: the rendered {a.role} profile is not XML: {e}")
    pathlib.Path(a.out).write_text(text, encoding="utf-8")
    return 0


def main() -> int:
    if sys.argv[1:2] == ["render"]:
        return render(sys.argv[2:])
    localhost = (PROFILES / "localhost.xml").read_text(encoding="utf-8")
    wanted = {role: template(role, localhost) for role in ROLES}
    if sys.argv[1:] == ["--check"]:
        stale = [r for r, t in wanted.items()
                 if not (HERE / f"{r}.xml.in").exists()
                 or (HERE / f"{r}.xml.in").read_text(encoding="utf-8") != t]
        if stale:
            print(f"multihost-profile: {', '.join(s + '.xml.in' for s in stale)} in {HERE} not up "
                  "to date with localhost.xml; run deploy/profiles/multihost/multihost-profile.py",
                  file=sys.stderr)
            return 1
        return 0
    if sys.argv[1:]:
        print(__doc__, file=sys.stderr)
        return 2
    for role, text in wanted.items():
        (HERE / f"{role}.xml.in").write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
