#!/usr/bin/env python3
"""What a capture of the test hosts' bridge holds (tests/multihost/lib_hosts.sh's start_capture:
a classic pcap of Ethernet frames). Standard library only.

  pcap_report.py FILE [--allowed ADDR,ADDR,...] [--domain D] [--ds-port P]... [--window S]
                      [--text STRING]...

Prints key=value lines:
  frames, bytes            every frame of the capture (bytes: on the wire, Ethernet included)
  arp                      ARP frames (address resolution between the hosts)
  other_frames             frames neither IPv4 nor ARP (IPv6, STP, LLDP, …)
  addresses                every IPv4 source and destination seen
  foreign                  IPv4 addresses outside --allowed (with --allowed)
  multicast                IPv4 packets to a multicast or broadcast address
  non_udp                  IPv4 packets that are not UDP (ICMP of the harness's pings, …)
  rtps                     UDP datagrams that are RTPS messages (start with "RTPS")
  first_rtps_s             time of the first RTPS datagram [s] (capture clock)
  discovery_packets/_bytes RTPS datagrams to a metatraffic port of domain D (RTPS port
                           mapping: 7400 + 250 D + 10 + 2 i; 7400 + 250 D multicast) or to a
                           --ds-port, within --window seconds of the first RTPS datagram (all
                           when no window); bytes: the UDP payload
  user_packets/_bytes      RTPS datagrams to a user-traffic port of domain D (7400 + 250 D +
                           11 + 2 i) in the same window
  user_start_s             per direction between two addresses SRC>DST, the time of its first
                           user-port datagram after the first RTPS datagram [s]: the writers'
                           heartbeats and the readers' acknacks begin as soon as an endpoint of
                           SRC matched one of DST, so the latest of them is when the last pair of
                           hosts had discovered each other (the system's discovery, on the wire)
  text[STRING]             occurrences of STRING in the frames' bytes (with --text)
Exit 1 when --allowed is given and a foreign address, a multicast packet or another frame is
there (the list is printed first), 2 on a malformed file.
"""
import argparse
import ipaddress
import struct
import sys


def frames(path):
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 24:
        sys.exit(f"pcap_report: {path}: not a pcap file ({len(data)} bytes)")
    magic = data[:4]
    if magic in (b"\xd4\xc3\xb2\xa1", b"\x4d\x3c\xb2\xa1"):
        endian, nano = "<", magic == b"\x4d\x3c\xb2\xa1"
    elif magic in (b"\xa1\xb2\xc3\xd4", b"\xa1\xb2\x3c\x4d"):
        endian, nano = ">", magic == b"\xa1\xb2\x3c\x4d"
    else:
        print(f"pcap_report: {path}: not a classic pcap file", file=sys.stderr)
        sys.exit(2)
    linktype = struct.unpack(endian + "I", data[20:24])[0]
    if linktype != 1:
        print(f"pcap_report: {path}: link type {linktype}, expected Ethernet (1)", file=sys.stderr)
        sys.exit(2)
    off = 24
    while off + 16 <= len(data):
        sec, frac, incl, orig = struct.unpack(endian + "IIII", data[off:off + 16])
        off += 16
        if off + incl > len(data):
            break  # the last record cut short (a capture ended mid-write): left out
        yield sec + frac / (1e9 if nano else 1e6), data[off:off + incl], orig
        off += incl


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pcap")
    ap.add_argument("--allowed", default="")
    ap.add_argument("--domain", type=int)
    ap.add_argument("--ds-port", type=int, action="append", default=[])
    ap.add_argument("--window", type=float)
    ap.add_argument("--text", action="append", default=[])
    a = ap.parse_args()
    allowed = {ipaddress.IPv4Address(x) for x in a.allowed.split(",") if x}

    n = nbytes = arp = other = multicast = non_udp = rtps = 0
    addresses, foreign = set(), set()
    first_rtps = None
    datagrams = []  # (time, dst port, payload length)
    texts = {t: 0 for t in a.text}
    for t, frame, orig in frames(a.pcap):
        n += 1
        nbytes += orig
        for s in texts:
            texts[s] += frame.count(s.encode())
        if len(frame) < 14:
            other += 1
            continue
        ethertype = struct.unpack("!H", frame[12:14])[0]
        if ethertype == 0x0806:
            arp += 1
            continue
        if ethertype != 0x0800:
            other += 1
            continue
        ip = frame[14:]
        if len(ip) < 20:
            other += 1
            continue
        ihl = (ip[0] & 0x0F) * 4
        src, dst = ipaddress.IPv4Address(ip[12:16]), ipaddress.IPv4Address(ip[16:20])
        addresses |= {src, dst}
        foreign |= {x for x in (src, dst) if allowed and x not in allowed}
        if dst.is_multicast or dst == ipaddress.IPv4Address("255.255.255.255") or \
                (allowed and int(dst) & 0xFF == 0xFF):
            multicast += 1
        if ip[9] != 17:
            non_udp += 1
            continue
        udp = ip[ihl:]
        if len(udp) < 8:
            continue  # cut by the snapshot length: no ports to tell
        dport = struct.unpack("!H", udp[2:4])[0]
        payload = udp[8:]
        if payload[:4] == b"RTPS":
            rtps += 1
            first_rtps = t if first_rtps is None else first_rtps
            datagrams.append((t, dport, len(payload), f"{src}>{dst}"))

    disc = [0, 0]
    user = [0, 0]
    if a.domain is not None:
        base = 7400 + 250 * a.domain
        first_user = {}
        for t, port, length, pair in datagrams:
            off = port - base
            if (off == 1 or (off >= 11 and off % 2 == 1 and off < 250)) and pair not in first_user:
                first_user[pair] = t - first_rtps
        for t, port, length, _ in datagrams:
            if a.window is not None and t - first_rtps > a.window:
                continue
            off = port - base
            if port in a.ds_port or off == 0 or (off >= 10 and off % 2 == 0 and off < 250):
                disc[0] += 1
                disc[1] += length
            elif off == 1 or (off >= 11 and off % 2 == 1 and off < 250):
                user[0] += 1
                user[1] += length
    print(f"frames={n} bytes={nbytes} arp={arp} other_frames={other} multicast={multicast} "
          f"non_udp={non_udp} rtps={rtps}")
    print("addresses=" + ",".join(str(x) for x in sorted(addresses)))
    if allowed:
        print("foreign=" + ",".join(str(x) for x in sorted(foreign)))
    if first_rtps is not None:
        print(f"first_rtps_s={first_rtps:.6f}")
    if a.domain is not None:
        print(f"window_s={a.window if a.window is not None else 'all'} "
              f"discovery_packets={disc[0]} discovery_bytes={disc[1]} "
              f"user_packets={user[0]} user_bytes={user[1]}")
    if a.domain is not None and first_user:
        print("user_start_s=" + ",".join(f"{k}:{v:.3f}" for k, v in sorted(first_user.items()))
              + f" latest={max(first_user.values()):.3f}")
    for s, c in texts.items():
        print(f"text[{s}]={c}")
    if allowed and (foreign or multicast or other):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
