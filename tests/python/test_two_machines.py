"""Watching from another machine, for real: docs/telemetry.md's two-machine setup.

A network namespace joined to the root namespace by a veth pair plays the lab
machine. zenohd (crates.io, 1.10.2) runs there as the router; the plant, the FMU
(fmpy, in this process) and the bridge run in the root namespace, the bridge with
the page's own JSON5 config. A subscriber inside the namespace
(tests/python/netns_peer.py under `ip netns exec`) must receive every sample of a
run, over TCP and over TLS with a CA and certificate made here by openssl, and the
bridge's status queryable must answer it through the router. With its default
config the bridge is unreachable from there. Then the iceoryx2 side: a bridge in
the lab namespace still sees the root namespace's legs (ip netns exec keeps /tmp
and /dev/shm), one with its own /tmp/iceoryx2 and /dev/shm does not, and one
running as another user cannot join at all.

Needs root, iproute2, openssl, util-linux and zenohd (`cargo xtask test` installs
it into target/zenohd/; QUADLEG_ZENOHD names another). A missing one fails the
test: it is never skipped. The only addresses used are 10.231.X.1 (root side) and
10.231.X.2 (lab side) of a /30, with X picked free at each run; the namespace and
every process are removed even when a test fails.
"""

import json
import os
import queue
import random
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import zenoh

from conftest import BRIDGE, ROOT, documented as documented_in, free_port, shm_fmu, sockets_of, unique_leg, zenoh_client, zenoh_client_config
from test_bridge import LOOPBACK, Collector, paced, wait_alive

ZENOHD = Path(os.environ.get("QUADLEG_ZENOHD", ROOT / "target/zenohd/bin/zenohd"))
PEER = Path(__file__).with_name("netns_peer.py")
DOC = ROOT / "docs/telemetry.md"
PREFIX = "qltm"  # this test's namespaces and links: qltm-<pid>, qltm<pid>r, qltm<pid>n
DOC_ROUTER = "192.0.2.10"  # the router's address in the page's examples
RUN = 3.0  # seconds of a full run at 1 kHz
TELEMETRY = "application/octet-stream;quadleg.Telemetry.v1"


def sh(*args, check=True):
    return subprocess.run([str(a) for a in args], check=check, capture_output=True, text=True, timeout=30)


def documented(name):
    """A fenced block of docs/telemetry.md, marked `<!-- example: NAME -->`."""
    return documented_in("telemetry.md", name)


class Started:
    """A process a test started, stopped by its PID: SIGTERM, then SIGKILL."""

    def __init__(self, args, ready=None, **kw):
        self.args = [str(a) for a in args]
        self.lines = queue.Queue()
        self.seen = []
        kw.setdefault("stdin", subprocess.DEVNULL)
        if ready:
            kw["stderr"] = subprocess.PIPE
            kw["text"] = True
        self.proc = subprocess.Popen(self.args, **kw)
        if ready:
            threading.Thread(target=self._read, args=(self.proc.stderr,), daemon=True).start()
            try:
                self.expect(ready, 20)
            except BaseException:
                self.stop()
                raise

    def _read(self, stream):
        for line in stream:
            self.lines.put(line.rstrip("\n"))
        self.lines.put(None)

    def expect(self, word, timeout=10.0):
        """Waits for a line containing `word`; fails with what came instead."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                line = self.lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                raise AssertionError(f"{self.args[:6]}: no `{word}` within {timeout} s in {self.seen}") from None
            if line is None:
                raise AssertionError(f"{self.args[:6]}: exited ({self.proc.poll()}) without `{word}`: {self.seen}")
            self.seen.append(line)
            if word in line:
                return line

    def rest(self):
        """Every line so far; call after stop()."""
        while True:
            try:
                line = self.lines.get(timeout=2)
            except queue.Empty:
                break
            if line is None:
                break
            self.seen.append(line)
        return self.seen

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        return self.proc.returncode


class Lab:
    """The lab machine: a network namespace with one end of a veth pair."""

    def __init__(self):
        self.ns = f"{PREFIX}-{os.getpid()}"
        self.host_if, self.lab_if = f"{PREFIX}{os.getpid()}r", f"{PREFIX}{os.getpid()}n"
        used = sh("ip", "-4", "-o", "addr").stdout + sh("ip", "-4", "route").stdout
        taken = {int(x) for x in re.findall(r"\b10\.231\.(\d+)\.", used)}
        x = random.choice([i for i in range(1, 255) if i not in taken])
        self.host_ip, self.lab_ip = f"10.231.{x}.1", f"10.231.{x}.2"
        self.started = []

    def create(self):
        sh("ip", "netns", "add", self.ns)
        sh("ip", "link", "add", self.host_if, "type", "veth", "peer", "name", self.lab_if, "netns", self.ns)
        # No IPv6 link-local addresses: the pair carries only the two addresses below.
        sh("ip", "link", "set", self.host_if, "addrgenmode", "none")
        sh("ip", "-n", self.ns, "link", "set", self.lab_if, "addrgenmode", "none")
        sh("ip", "addr", "add", f"{self.host_ip}/30", "dev", self.host_if)
        sh("ip", "-n", self.ns, "addr", "add", f"{self.lab_ip}/30", "dev", self.lab_if)
        sh("ip", "link", "set", self.host_if, "up")
        sh("ip", "-n", self.ns, "link", "set", self.lab_if, "up")
        sh("ip", "-n", self.ns, "link", "set", "lo", "up")

    def start(self, args, ready=None, **kw):
        """A process in the lab namespace (`ip netns exec` execs it: its PID is ours)."""
        p = Started(["ip", "netns", "exec", self.ns, *args], ready, **kw)
        self.started.append(p)
        return p

    def peer(self, out, *args, **kw):
        """netns_peer.py watch, inside the namespace; its stdout lines are expect()ed."""
        p = self.start([sys.executable, PEER, "watch", *args, "--out", out], stdout=subprocess.PIPE, text=True, **kw)
        threading.Thread(target=p._read, args=(p.proc.stdout,), daemon=True).start()
        p.out = Path(out)
        return p

    def stop_all(self):
        for p in reversed(self.started):
            p.stop()
        self.started.clear()

    def remove(self):
        self.stop_all()
        sh("ip", "netns", "del", self.ns, check=False)
        sh("ip", "link", "del", self.host_if, check=False)  # gone with the namespace, normally


def remove_stale():
    """This test's namespaces and links left by a run that was killed."""
    for line in sh("ip", "netns", "list").stdout.splitlines():
        m = re.fullmatch(rf"{PREFIX}-(\d+)", line.split()[0])
        if m and not Path(f"/proc/{m.group(1)}").exists():
            sh("ip", "netns", "del", m.group(0), check=False)
    for link in json.loads(sh("ip", "-j", "link", "show").stdout):
        m = re.fullmatch(rf"{PREFIX}(\d+)r", link["ifname"])
        if m and not Path(f"/proc/{m.group(1)}").exists():
            sh("ip", "link", "del", m.group(0), check=False)


@pytest.fixture(scope="module")
def lab():
    assert os.geteuid() == 0, "network namespaces need root"
    for tool in ["ip", "openssl", "unshare", "setpriv"]:
        assert shutil.which(tool), f"`{tool}` is missing (iproute2, openssl, util-linux)"
    assert ZENOHD.is_file(), f"{ZENOHD} is missing: `cargo xtask test` installs it (or set QUADLEG_ZENOHD)"
    remove_stale()
    lab = Lab()
    try:
        lab.create()
        yield lab
    finally:
        lab.remove()


@pytest.fixture
def stop_after(lab):
    """Stops what a test started in the lab, before the next test starts its own."""
    yield
    lab.stop_all()


@pytest.fixture(scope="module")
def certs(lab, tmp_path_factory):
    """The page's openssl commands for the lab's router address, and a second CA."""
    d = tmp_path_factory.mktemp("certs")
    r = subprocess.run(["bash", "-euc", documented("certs").replace(DOC_ROUTER, lab.lab_ip)], cwd=d, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", "/CN=another CA", "-keyout", "other.key", "-out", "other.pem"],
        cwd=d, capture_output=True, text=True, timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert f"IP Address:{lab.lab_ip}" in sh("openssl", "x509", "-in", d / "zenohd.pem", "-noout", "-text").stdout
    return d


def for_this_run(text, lab, certs):
    """A documented config with the lab's address and this run's certificates."""
    return text.replace(DOC_ROUTER, lab.lab_ip).replace("/etc/quadleg/", f"{certs}/")


def start_router(lab, certs, tmp_path):
    config = tmp_path / "router.json5"
    config.write_text(for_this_run(documented("router.json5"), lab, certs))
    log = tmp_path / "zenohd.log"
    with open(log, "w") as f:
        router = lab.start([ZENOHD, "-c", config], stdout=f, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 20
    for port in [7447, 7448]:
        while True:
            assert router.proc.poll() is None, f"zenohd exited: {log.read_text()[-2000:]}"
            try:
                socket.create_connection((lab.lab_ip, port), timeout=0.5).close()
                break
            except OSError:
                assert time.monotonic() < deadline, f"zenohd does not listen on {port}: {log.read_text()[-2000:]}"
                time.sleep(0.1)
    router.log = log
    return router


def robot_config(name, lab, certs, tmp_path):
    """The page's robot config, connecting to the lab, listening on a free loopback port."""
    path = tmp_path / name
    text = for_this_run(documented(name), lab, certs)
    assert '"tcp/127.0.0.1:7447"' in text
    path.write_text(text.replace('"tcp/127.0.0.1:7447"', f'"tcp/127.0.0.1:{free_port()}"'))
    return path


def tcp_peers(pid):
    """(remote address, remote port) of the process's established TCP connections."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            m = re.match(r"socket:\[(\d+)\]", os.readlink(fd))
        except OSError:
            continue
        if m:
            inodes.add(m.group(1))
    peers = []
    for line in Path(f"/proc/{pid}/net/tcp").read_text().splitlines()[1:]:
        fields = line.split()
        if fields[9] in inodes and fields[3] == "01":  # ESTABLISHED
            address, port = fields[2].split(":")
            peers.append((socket.inet_ntoa(struct.pack("<I", int(address, 16))), int(port, 16)))
    return peers


def finished(peer, timeout=40.0):
    peer.expect("done", timeout)
    peer.proc.wait(timeout=10)
    return json.loads(peer.out.read_text())


def watched(record):
    """q, tau, rmse_norm, energy of a netns_peer record, in test_bridge.WATCH's order."""
    return record[2:10]


def through_the_router(lab, certs, tmp_path, slave, plant, bridge, config):
    """One 3-s run with the bridge on `config`, watched from behind the router."""
    router = start_router(lab, certs, tmp_path)
    leg = unique_leg("tm")
    plant(leg)
    n = round(RUN * 1000)
    peer = lab.peer(tmp_path / "got.json", "--connect", "tcp/127.0.0.1:7447", "--leg", leg, "--count", n, "--open-for", "5")
    peer.expect("ready")
    b = bridge("--config", str(robot_config(config, lab, certs, tmp_path)))
    s = shm_fmu(slave, leg)  # initializing announces the leg: the token reaches the lab
    peer.expect("alive", 10)
    connections = tcp_peers(b.proc.pid)
    rows = paced(s, 0.0, RUN)
    got = finished(peer)
    return leg, got, rows, connections, router


def check_every_sample(leg, got, rows):
    n = len(rows)
    seqs = [r[0] for r in got["records"]]
    assert got["opened"] and got["routers"], got["error"]
    assert seqs == list(range(n)), f"{len(seqs)} samples, first gaps at {[i for i, x in enumerate(seqs) if x != i][:5]}"
    assert [r[1] for r in got["records"]] == list(range(1, n + 1)), "ticks"
    assert set(got["encodings"]) == {TELEMETRY}
    for k, (r, row) in enumerate(zip(got["records"], rows)):
        assert watched(r) == row, f"sample {k}: the FMU's outputs, bit for bit"
    status = got["status"]
    assert status, "the status queryable answered through the router"
    assert status["leg"] == leg and status["latest"]["tick"] == n
    assert status["latest"]["q"] == rows[-1][:3]
    assert status["metrics"]["rmse_norm"] == rows[-1][6] and status["metrics"]["energy"] == rows[-1][7]
    assert status["bridge"] == {"received": n, "lost": 0, "published": n}


def test_every_sample_reaches_the_lab_through_the_router_over_tcp(lab, certs, stop_after, tmp_path, slave, plant, bridge):
    leg, got, rows, connections, _ = through_the_router(lab, certs, tmp_path, slave, plant, bridge, "robot.json5")
    check_every_sample(leg, got, rows)
    assert (lab.lab_ip, 7447) in connections, connections


def client(endpoint, ca=None):
    return zenoh_client_config(endpoint, ca)


def test_every_sample_reaches_the_lab_over_tls_and_a_client_without_the_ca_is_refused(
    lab, certs, stop_after, tmp_path, slave, plant, bridge
):
    leg, got, rows, connections, router = through_the_router(lab, certs, tmp_path, slave, plant, bridge, "robot-tls.json5")
    check_every_sample(leg, got, rows)
    to_lab = [c for c in connections if c[0] == lab.lab_ip]
    assert to_lab == [(lab.lab_ip, 7448)], f"the bridge's only link to the lab is TLS: {connections}"
    tls = f"tls/{lab.lab_ip}:7448"
    for refused in [client(tls), client(tls, certs / "other.pem"), client(f"tcp/{lab.lab_ip}:7448")]:
        with pytest.raises(zenoh.ZError):
            zenoh.open(refused).close()
    with zenoh.open(client(tls, certs / "ca.pem")) as session:
        assert list(session.info.routers_zid()), "with the CA, the same client is let in"
    log = router.log.read_text()
    assert log.count("received fatal alert: UnknownCA") == 2, log[-3000:]  # no CA, another CA
    assert "InvalidContentType" in log, log[-3000:]  # plain TCP to the TLS port


def test_the_default_bridge_cannot_be_reached_from_the_lab(lab, certs, stop_after, tmp_path, slave, plant, bridge):
    start_router(lab, certs, tmp_path)
    leg = unique_leg("iso")
    plant(leg)
    port = free_port()
    while port in (7447, 7448):
        port = free_port()
    b = bridge(port=port)  # no --config: loopback only, no scouting, connects to nothing
    listening = {p for _, _, p in sockets_of(b.proc.pid)}
    assert all(a in LOOPBACK for _, a, _ in sockets_of(b.proc.pid))
    direct = lab.peer(tmp_path / "direct.json", "--connect", f"tcp/{lab.host_ip}:{port}", "--leg", leg, "--open-for", "2")
    own_loopback = lab.peer(tmp_path / "loop.json", "--connect", f"tcp/127.0.0.1:{port}", "--leg", leg, "--open-for", "2")
    behind = lab.peer(
        tmp_path / "behind.json", "--connect", "tcp/127.0.0.1:7447", "--leg", leg, "--until-eof", "--open-for", "5", stdin=subprocess.PIPE
    )
    behind.expect("ready")
    probe = tmp_path / "probe.json"
    r = sh("ip", "netns", "exec", lab.ns, sys.executable, PEER, "probe", lab.host_ip, *sorted(listening), "--out", probe)
    assert r.returncode == 0, r.stderr
    with zenoh_client(b.port) as session:  # the control: on the robot, the bridge is there
        here = Collector(session, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg)
        wait_alive(session, leg)
        rows = paced(s, 0.0, 1.0)
        time.sleep(0.3)
    behind.proc.stdin.close()  # the run is over: the lab's subscriber stops
    assert [r[2] for r in here.records] == list(range(len(rows)))
    assert set(json.loads(probe.read_text()).values()) == {"ConnectionRefusedError"}, probe.read_text()
    for peer in [direct, own_loopback]:
        peer.expect("unreachable", 10)
        peer.proc.wait(timeout=10)
        got = json.loads(peer.out.read_text())
        assert not got["opened"] and got["attempts"] > 1, got
    got = finished(behind, 20)
    assert got["opened"] and got["routers"]
    assert got["records"] == [] and not got["alive"] and got["status"] is None, "nothing of the bridge behind the router"


def test_a_bridge_in_another_network_namespace_sees_the_legs(lab, stop_after, tmp_path, slave, plant):
    """ip netns exec makes a mount namespace too, but keeps /tmp and /dev/shm: the
    iceoryx2 services, their shared memory and their sockets are the same files."""
    leg = unique_leg("ns")
    plant(leg)
    port = free_port()
    b = lab.start([BRIDGE, "--port", port], ready="zenoh on")
    assert os.readlink(f"/proc/{b.proc.pid}/ns/net") != os.readlink("/proc/self/ns/net")
    peer = lab.peer(tmp_path / "got.json", "--connect", f"tcp/127.0.0.1:{port}", "--leg", leg, "--count", "1000", "--open-for", "5")
    peer.expect("ready")
    s = shm_fmu(slave, leg)
    peer.expect("alive", 10)
    rows = paced(s, 0.0, 1.0)
    got = finished(peer)
    assert [r[0] for r in got["records"]] == list(range(1000))
    assert [watched(r) for r in got["records"]] == rows
    assert got["status"]["bridge"] == {"received": 1000, "lost": 0, "published": 1000}


PRIVATE = 'mount -t tmpfs quadleg-private /tmp/iceoryx2 && mount -t tmpfs quadleg-private /dev/shm && exec "$0" "$@"'


def test_a_bridge_with_its_own_tmp_and_dev_shm_sees_nothing(stop_after, slave, plant, bridge):
    """What a container without --ipc=host and a shared /tmp gets: empty iceoryx2
    files of its own. Both are private, so it cannot touch the real services."""
    leg = unique_leg("priv")
    plant(leg)  # the plant has made /tmp/iceoryx2, the mount point
    port = free_port()
    private = Started(["unshare", "--mount", "--propagation", "private", "sh", "-c", PRIVATE, BRIDGE, "--port", port], ready="zenoh on")
    try:
        control = bridge()
        with zenoh_client(control.port) as here, zenoh_client(port) as there:
            seen = Collector(here, f"quadleg/{leg}/telemetry")
            unseen = Collector(there, f"quadleg/{leg}/telemetry")
            tokens = []
            there.liveliness().declare_subscriber("quadleg/*/alive", lambda s: tokens.append(str(s.key_expr)), history=True)
            s = shm_fmu(slave, leg)
            wait_alive(here, leg)
            rows = paced(s, 0.0, 1.0)
            time.sleep(1.2)  # past the private bridge's one-second rescan
        assert [r[2] for r in seen.records] == list(range(len(rows))), "the control bridge saw the run"
        assert unseen.records == [] and tokens == []
    finally:
        assert private.stop() == 0
    lines = private.rest()
    assert not [line for line in lines if "appeared" in line or "skipping" in line], lines


def test_a_bridge_running_as_another_user_cannot_join(plant):
    plant(unique_leg("uid"))  # /tmp/iceoryx2 exists, drwxr-x--- root
    r = subprocess.run(
        ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", str(BRIDGE), "--port", str(free_port())],
        capture_output=True, text=True, timeout=20,
    )
    assert r.returncode == 1 and "cannot create an iceoryx2 node" in r.stderr, r.stderr
