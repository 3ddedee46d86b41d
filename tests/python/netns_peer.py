"""The lab machine's side of tests/python/test_two_machines.py, run inside its network
namespace (`ip netns exec NS python netns_peer.py …`), so that everything it
reaches, it reaches over the network the test built.

`watch`: a zenoh client that subscribes to one leg's telemetry and liveliness,
says `ready` (subscribed) and `alive` (the leg's token arrived) on stdout, stops
after --count samples or --timeout seconds (or, with --until-eof, when its stdin
closes), queries the leg's status, and writes
what it got to --out as JSON. A client that cannot open its session writes
{"opened": false, "error": …} and exits 0, so a refusal can be asserted.

`probe HOST PORT…`: plain TCP connects, written as {port: "connected" | error}."""

import argparse
import json
import socket
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))

from quadleg_ipc import decode_telemetry  # noqa: E402  (generated from the Rust struct)


def say(word):
    print(word, flush=True)


def config(zenoh, endpoint, ca):
    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    if ca:
        conf.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(ca))
    return conf


def watch(a):
    import zenoh

    result = {"opened": False, "attempts": 0, "error": None, "alive": False, "records": [], "encodings": [], "status": None}
    deadline = time.monotonic() + a.open_for
    while True:
        result["attempts"] += 1
        try:
            session = zenoh.open(config(zenoh, a.connect, a.ca))
            break
        except zenoh.ZError as e:
            result["error"] = str(e)
            if time.monotonic() >= deadline:
                Path(a.out).write_text(json.dumps(result))
                say("unreachable")
                return
            time.sleep(0.2)
    result["opened"] = True
    lock, done = threading.Lock(), threading.Event()

    def on_sample(sample):
        records = decode_telemetry(sample.payload.to_bytes())
        with lock:
            result["encodings"].append(str(sample.encoding))
            # seq, tick, q, tau, rmse_norm, energy: JSON keeps every double exactly
            result["records"].extend([r.seq, r.tick, *r.q, *r.tau, r.rmse_norm, r.energy] for r in records)
            if a.count and len(result["records"]) >= a.count:
                done.set()

    def on_alive(sample):
        if sample.kind == zenoh.SampleKind.PUT and not result["alive"]:
            result["alive"] = True
            say("alive")

    subscriber = session.declare_subscriber(f"quadleg/{a.leg}/telemetry", on_sample)
    liveliness = session.liveliness().declare_subscriber(f"quadleg/{a.leg}/alive", on_alive, history=True)
    result["routers"] = [str(z) for z in session.info.routers_zid()]
    say("ready")
    if a.until_eof:
        sys.stdin.read()  # the test closes our stdin when its run is over
    else:
        done.wait(a.timeout)
    # The bridge drops a leg 0.5 s after its last sample: ask at once.
    for _ in range(3):
        replies = [r.ok for r in session.get(f"quadleg/{a.leg}/status", timeout=2.0) if r.ok]
        if replies:
            result["status"] = json.loads(replies[0].payload.to_string())
            break
        if not result["alive"]:
            break
    subscriber.undeclare()
    liveliness.undeclare()
    session.close()
    with lock:
        Path(a.out).write_text(json.dumps(result))
    say("done")


def probe(a):
    found = {}
    for port in a.ports:
        try:
            with socket.create_connection((a.host, port), timeout=2):
                found[port] = "connected"
        except OSError as e:
            found[port] = type(e).__name__
    Path(a.out).write_text(json.dumps(found))


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command", required=True)
    w = sub.add_parser("watch")
    w.add_argument("--connect", required=True, help="the zenoh endpoint, e.g. tcp/127.0.0.1:7447")
    w.add_argument("--ca", help="root_ca_certificate for a tls/ endpoint")
    w.add_argument("--leg", required=True)
    w.add_argument("--count", type=int, default=0, help="stop after this many samples")
    w.add_argument("--timeout", type=float, default=30.0, help="stop after this many seconds anyway")
    w.add_argument("--until-eof", action="store_true", help="stop when stdin closes instead")
    w.add_argument("--open-for", type=float, default=0.0, help="keep trying to open the session this long")
    w.add_argument("--out", required=True)
    p = sub.add_parser("probe")
    p.add_argument("host")
    p.add_argument("ports", type=int, nargs="+")
    p.add_argument("--out", required=True)
    a = parser.parse_args()
    watch(a) if a.command == "watch" else probe(a)


if __name__ == "__main__":
    main()
