"""The README and docs/ name only what exists: every `cargo xtask` subcommand, every
flag given to one of the project's commands, and every link and anchor. What
exists is read from the commands' own --help and from the docs' headings, so a
renamed flag or heading fails here rather than in a reader's terminal."""

import functools
import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BINARIES = {
    "quadleg": "QUADLEG_BIN",
    "quadleg-run": "QUADLEG_RUN",
    "quadleg-plant": "QUADLEG_PLANT",
    "quadleg-bridge": "QUADLEG_BRIDGE",
}
FLAG = re.compile(r"--[a-z][a-z0-9-]*")


def prose_and_code(path):
    """(line number, text, in a code block) for each line of a Markdown file."""
    fenced = False
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        yield n, line, fenced


def code_of(line, fenced):
    """The parts of a line that are code: the whole line in a block, else its spans."""
    return [line] if fenced else re.findall(r"`([^`]+)`", line)


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to dashes."""
    text = re.sub(r"`|\*\*?|_(?=\w)|(?<=\w)_", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


@functools.cache
def anchors(path):
    seen, out = {}, set()
    for _, line, fenced in prose_and_code(path):
        m = None if fenced else re.match(r"#{1,6}\s+(.*)", line)
        if m:
            s = slug(m.group(1))
            k = seen.get(s, 0)
            seen[s] = k + 1
            out.add(s if k == 0 else f"{s}-{k}")
    return out


def test_every_link_and_anchor_exists():
    broken = []
    for doc in DOCS:
        for n, line, fenced in prose_and_code(doc):
            if fenced:
                continue
            for target in re.findall(r"\]\(([^)\s]+)\)", line):
                if re.match(r"[a-z]+:", target):
                    continue
                path, _, anchor = target.partition("#")
                file = (doc.parent / path).resolve() if path else doc
                if not file.exists():
                    broken.append(f"{doc.name}:{n}: {target}: no such file")
                elif anchor and file.suffix == ".md" and anchor not in anchors(file):
                    broken.append(f"{doc.name}:{n}: {target}: no heading has the anchor #{anchor}")
    assert not broken, "\n".join(broken)


@functools.cache
def xtask_usage():
    done = subprocess.run(["cargo", "xtask", "--help"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def xtask_commands():
    """Each subcommand of `cargo xtask --help`, with the flags its line names."""
    commands = {}
    for line in xtask_usage().splitlines():
        m = re.match(r"  ([a-z][a-z0-9-]*)((?: --[a-z-]+)*)", line)
        if m:
            commands.setdefault(m.group(1), set()).update(FLAG.findall(m.group(2)))
    return commands


def test_every_xtask_subcommand_named_exists():
    commands = xtask_commands()
    assert {"test", "fmu", "cross", "bench", "generate"} <= commands.keys(), commands
    wrong = []
    for doc in DOCS:
        for n, line, fenced in prose_and_code(doc):
            for code in code_of(line, fenced):
                for m in re.finditer(r"cargo xtask ([a-z][a-z0-9-]*)((?: --[a-z-]+)*)", code):
                    sub, flags = m.group(1), set(FLAG.findall(m.group(2)))
                    if sub not in commands:
                        wrong.append(f"{doc.name}:{n}: `cargo xtask {sub}` does not exist")
                    elif flags - commands[sub]:
                        wrong.append(f"{doc.name}:{n}: `cargo xtask {sub}` has no {sorted(flags - commands[sub])}")
    assert not wrong, "\n".join(wrong)


def binary(name):
    path = os.environ.get(BINARIES[name]) or str(ROOT / "target" / "release" / name)
    if not Path(path).is_file():
        pytest.fail(f"{name} is not built ({BINARIES[name]} or target/release/{name}); cargo xtask test builds it")
    return path


@functools.cache
def flags_of(name, sub=None):
    args = [binary(name), *([sub] if sub else []), "--help"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return set(FLAG.findall(done.stdout)) | {"--help", "--version"}


QUADLEG_SUBCOMMANDS = ("study", "map", "defaults")
# A command name, not part of a path's middle, a Python module (`-m quadleg`), a
# cargo target or package (`--bin quadleg-run`, `-p quadleg-plant`) or an
# identifier (`quadleg.map`, `quadleg_ipc`).
CALL = re.compile(r"(?<![\w.-])(?<!-m )(?:[\w./]*/)?(quadleg(?:-run|-plant|-bridge)?)(?=\s|$)")
CARGO_NAMES = ("--bin ", "-p ", "--package ")


def calls(code):
    """(command, subcommand, [flags]) for each project command a piece of code runs;
    its arguments end at a pipe, `&&`, `;` or a comment."""
    for m in CALL.finditer(code):
        rest = re.split(r"\s(?:\||&&|;|#)\s?|\s{2,}#", code[m.end():])[0].split()
        before = code[: m.start()]
        if before.endswith(CARGO_NAMES):
            # A cargo target or package: a call only when `cargo run` runs it with
            # arguments after `--` (`cargo run --bin quadleg -- study`); after
            # `cargo test -p X --` they are the test harness's.
            command = re.split(r"&&|;|\|", before)[-1]
            if "cargo run" not in command or rest[:1] != ["--"]:
                continue
        if rest[:1] == ["--"]:
            rest = rest[1:]
        sub = None
        if m.group(1) == "quadleg" and rest and rest[0] in QUADLEG_SUBCOMMANDS:
            sub, rest = rest[0], rest[1:]
        flags = [f for token in rest for f in FLAG.findall(token) if token.startswith("--") or token.startswith("[--")]
        yield m.group(1), sub, flags


def test_every_flag_given_to_a_command_exists():
    wrong, seen = [], 0
    for doc in DOCS:
        for n, line, fenced in prose_and_code(doc):
            for code in code_of(line, fenced):
                for name, sub, flags in calls(code):
                    for flag in flags:
                        seen += 1
                        if flag not in flags_of(name, sub):
                            wrong.append(f"{doc.name}:{n}: `{name}{' ' + sub if sub else ''}` has no {flag}")
    assert seen > 50, f"only {seen} flags found: the scan is broken"
    assert not wrong, "\n".join(wrong)


def test_the_scan_finds_what_it_should():
    assert slug("Real time: `quadleg-run` and a plant (issue: x)") == "real-time-quadleg-run-and-a-plant-issue-x"
    assert list(calls("target/release/quadleg-run --leg leg0 --spin-us 100 | tee x")) == [("quadleg-run", None, ["--leg", "--spin-us"])]
    assert list(calls("cargo run --release --bin quadleg -- study --out x  # writes")) == [("quadleg", "study", ["--out"])]
    assert list(calls("python -m quadleg map s.toml --report")) == []
    assert list(calls("quadleg.map(x)")) == []
    assert list(calls("cargo build --release --bin quadleg-plant --bin quadleg-run && cargo xtask fmu")) == []
    assert list(calls("cargo bench -p quadleg-plant --bench ipc_roundtrip")) == []
    assert list(calls("cargo test -p quadleg-bridge -- --nocapture")) == []
