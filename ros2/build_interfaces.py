"""Builds ROS 2 message packages for rclpy on top of ROS 2's PyPI wheels, where
there is no colcon or ament_cmake: rosidl's own generators (C, Python, and the
C type supports Fast DDS and introspection use), then gcc.

    python ros2/build_interfaces.py PREFIX PACKAGE_DIR [PACKAGE_DIR ...]

Each PACKAGE_DIR is named for its package and holds `msg/*.msg`, as
`ros2/quadleg_msgs` and the vendored `ros2/msg/tf2_msgs` do. Run it with the
venv's Python, the one that has the `ros-kilted-*` wheels. It writes
`PREFIX/lib` (the type support libraries), `PREFIX/python` (the Python
packages) and `PREFIX/share` (their type descriptions and ament index entries);
then

    LD_LIBRARY_PATH=PREFIX/lib PYTHONPATH=PREFIX/python

lets rclpy import and use them. On a full ROS 2 install, build the same
packages with colcon instead: `ros2/quadleg_msgs` has its `package.xml` and
`CMakeLists.txt` (docs/ros2.md).

PREFIX is replaced only when the build succeeded, and only if this script
made it (it holds MARKER): the packages are built in a fresh directory beside
it, which then takes its place.
"""

from __future__ import annotations

import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile

# The C type supports rclpy's messages dispatch to: Fast DDS's, and
# introspection's (which other middlewares use).
TYPE_SUPPORTS = ("rosidl_typesupport_fastrtps_c", "rosidl_typesupport_introspection_c")
MARKER = ".quadleg-build-interfaces"
FIELD_TYPE = re.compile(r"^\s*([a-z][a-z0-9_]*)/([A-Z][A-Za-z0-9]*)")
# A bare `Header` field is std_msgs/Header.
BARE_HEADER = re.compile(r"^\s*Header\b")


def venv_prefix() -> pathlib.Path:
    return pathlib.Path(sys.prefix)


def direct_dependencies(package: str, msgs: list[pathlib.Path]) -> set[str]:
    """The other packages whose messages `msgs` use (`pkg/Type` fields)."""
    found = set()
    for msg in msgs:
        for line in msg.read_text().splitlines():
            m = FIELD_TYPE.match(line)
            if m and m.group(1) != package:
                found.add(m.group(1))
            elif BARE_HEADER.match(line):
                found.add("std_msgs")
    return found


def dependencies(package: str, msgs: list[pathlib.Path], shares: list[pathlib.Path]) -> list[str]:
    """Every package `msgs` need, nested ones included (a Header brings
    builtin_interfaces): a type's description names every type inside it, so
    its library links all of their packages'. Each package's `.msg` files are
    looked up in `shares`."""
    found, todo = set(), direct_dependencies(package, msgs)
    while todo:
        dep = todo.pop()
        if dep in found:
            continue
        found.add(dep)
        for share in shares:
            files = sorted((share / dep / "msg").glob("*.msg"))
            if files:
                todo |= direct_dependencies(dep, files) - found
                break
        else:
            raise SystemExit(f"build_interfaces: {package} needs {dep}, which is neither in the venv nor built here")
    return sorted(found)


def generate(package: str, root: pathlib.Path, msgs: list[pathlib.Path], out: pathlib.Path, share: list[pathlib.Path]):
    """Runs rosidl's generators as `rosidl generate` would. They are called
    directly: the wheels register each generator twice (an egg-info and a
    dist-info), which makes the `rosidl generate` command refuse to run."""
    from rosidl_generator_c.cli import GenerateC
    from rosidl_generator_py.cli import GeneratePython
    from rosidl_typesupport_c.cli import GenerateCTypesupport
    from rosidl_typesupport_fastrtps_c.cli import GenerateFastRTPSCTypesupport
    from rosidl_typesupport_introspection_c.cli import GenerateIntrospectionCTypesupport

    files = [f"{root}:{m.relative_to(root)}" for m in msgs]
    # The wheels' packages, and those built before this one in the same run.
    includes = [str(venv_prefix() / "share"), *map(str, share)]
    generators = {
        "c": GenerateC("c"),
        "py": GeneratePython("py", typesupport_implementations=["rosidl_typesupport_c", *TYPE_SUPPORTS]),
        "typesupport_c": GenerateCTypesupport("c", typesupport_implementations=list(TYPE_SUPPORTS)),
        "fastrtps_c": GenerateFastRTPSCTypesupport("fastrtps_c"),
        "introspection_c": GenerateIntrospectionCTypesupport("introspection_c"),
    }
    for name, generator in generators.items():
        generator.generate(package, files, includes, out / name / package)


class Compiler:
    def __init__(self, prefix: pathlib.Path, build: pathlib.Path):
        self.prefix = prefix
        self.lib = prefix / "lib"
        venv = venv_prefix()
        self.includes = [f"-I{build / d}" for d in ("c", "fastrtps_c", "introspection_c", "typesupport_c")]
        self.includes += [f"-I{venv / 'include'}"]
        self.includes += [f"-I{d}" for d in sorted((venv / "include").iterdir()) if d.is_dir()]
        self.link = [f"-L{self.lib}", f"-L{venv / 'lib'}", f"-Wl,-rpath,{venv / 'lib'}", "-Wl,-rpath,$ORIGIN"]

    def shared(self, name: str, sources: list[pathlib.Path], libs: list[str], extra: list[str] = (), python=False):
        """Compiles `sources` into `lib/<name>`; C++ when any source is. A
        library that does not call Python links with --no-undefined, so that a
        missing library fails here, not at import (Python's own symbols come
        from the interpreter that loads it)."""
        cxx = any(s.suffix == ".cpp" for s in sources)
        cmd = ["g++" if cxx else "gcc", "-shared", "-fPIC", "-O2", "-w"]
        cmd += (["-std=c++17"] if cxx else ["-std=c11"]) + self.includes + list(extra)
        cmd += [str(s) for s in sources] + ["-o", str(self.lib / name)] + self.link
        cmd += [] if python else ["-Wl,--no-undefined"]
        cmd += [f"-l{lib}" for lib in libs]
        run(cmd)


def run(cmd: list[str]):
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"build_interfaces: {' '.join(cmd[:1])} failed:\n{done.stderr[-4000:]}")


def build_package(pkg_dir: pathlib.Path, prefix: pathlib.Path, work: pathlib.Path):
    package = pkg_dir.name
    msgs = sorted((pkg_dir / "msg").glob("*.msg"))
    if not msgs:
        raise SystemExit(f"build_interfaces: {pkg_dir} has no msg/*.msg")
    deps = dependencies(package, msgs, [venv_prefix() / "share", prefix / "share"])
    generate(package, pkg_dir, msgs, work, [prefix / "share"])
    cc = Compiler(prefix, work)
    gen = lambda kind: work / kind / package  # noqa: E731
    c_sources = sorted((gen("c") / "msg" / "detail").glob("*.c"))
    base = f"{package}__rosidl_generator_c"
    cc.shared(f"lib{base}.so", c_sources, [f"{d}__rosidl_generator_c" for d in deps] + ["rosidl_runtime_c", "rcutils"])
    # Each type support library: its sources, the package's C library, the
    # same type support of every package it needs, and its runtime.
    supports = [
        ("rosidl_typesupport_fastrtps_c", "fastrtps_c", "msg/detail/*.cpp", ["fastcdr", "rcutils"],
         [f"-DROSIDL_TYPESUPPORT_FASTRTPS_C_BUILDING_DLL_{package}"]),
        ("rosidl_typesupport_introspection_c", "introspection_c", "msg/detail/*.c", [], []),
        ("rosidl_typesupport_c", "typesupport_c", "msg/*.cpp", ["rcpputils", "rcutils"], []),
    ]
    for support, generated, sources, runtime, flags in supports:
        cc.shared(
            f"lib{package}__{support}.so",
            sorted(gen(generated).glob(sources)),
            [base, *(f"{d}__{support}" for d in deps), *(f"{d}__rosidl_generator_c" for d in deps),
             support, "rosidl_runtime_c", *runtime],
            flags,
        )
    python = sysconfig.get_paths()["include"]
    import numpy

    py_flags = [f"-I{python}", f"-I{numpy.get_include()}"]
    cc.shared(
        f"lib{package}__rosidl_generator_py.so",
        sorted((gen("py") / "msg").glob("*_s.c")),
        [base, f"{package}__rosidl_typesupport_c"] + [f"{d}__rosidl_generator_py" for d in deps] + [f"{d}__rosidl_generator_c" for d in deps] + ["rosidl_runtime_c", "rcutils"],
        py_flags,
        python=True,
    )
    target = prefix / "python" / package
    shutil.copytree(gen("py") / "msg", target / "msg", ignore=shutil.ignore_patterns("*.c", "tmp"))
    (target / "__init__.py").write_text("")
    for support in ["rosidl_typesupport_c", *TYPE_SUPPORTS]:
        source = gen("py") / f"_{package}_s.ep.{support}.c"
        module = target / f"{package}_s__{support}.so"
        run(
            ["gcc", "-shared", "-fPIC", "-O2", "-w", *py_flags, *cc.includes, str(source), "-o", str(module)]
            + cc.link
            # PREFIX/python/<package>/ to PREFIX/lib, wherever PREFIX ends up.
            + ["-Wl,-rpath,$ORIGIN/../../lib", f"-l{package}__rosidl_generator_py", f"-l{package}__{support}", f"-l{base}", "-lrosidl_runtime_c"]
        )
    share = prefix / "share" / package / "msg"
    share.mkdir(parents=True)
    for f in (gen("c") / "msg").glob("*.json"):
        shutil.copy(f, share)
    # The .msg files and their .idl translations: what a later package's
    # generators read for a field of this one's types.
    for m in [*msgs, *(gen("c") / "tmp" / "msg").glob("*.idl")]:
        shutil.copy(m, share)
    index = prefix / "share" / "ament_index" / "resource_index"
    for kind, text in [("packages", ""), ("rosidl_interfaces", "\n".join(f"msg/{m.name}" for m in msgs))]:
        (index / kind).mkdir(parents=True, exist_ok=True)
        (index / kind / package).write_text(text)


def check_tools() -> list[str]:
    """What the build needs that is not there, each as a user would install it."""
    missing = [tool for tool in ("gcc", "g++") if shutil.which(tool) is None]
    if not (pathlib.Path(sysconfig.get_paths()["include"]) / "Python.h").is_file():
        missing.append("Python's headers (python3-dev)")
    for module, wheel in [("numpy", "numpy"), ("rosidl_generator_py", "ros-kilted-sensor-msgs"), ("catkin_pkg", "catkin_pkg")]:
        try:
            __import__(module)
        except ImportError:
            missing.append(f"{module} (pip install {wheel})")
    return missing


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    prefix = pathlib.Path(argv[0]).resolve()
    # The venv's generators first, before any sourced ROS 2 install's.
    os.environ["AMENT_PREFIX_PATH"] = os.pathsep.join(
        p for p in [str(venv_prefix()), os.environ.get("AMENT_PREFIX_PATH", "")] if p
    )
    missing = check_tools()
    if missing:
        print(f"build_interfaces: missing {', '.join(missing)}", file=sys.stderr)
        return 1
    if prefix.exists() and not (prefix / MARKER).is_file():
        print(f"build_interfaces: {prefix} exists and was not made by this script; not replacing it", file=sys.stderr)
        return 1
    prefix.parent.mkdir(parents=True, exist_ok=True)
    fresh = pathlib.Path(tempfile.mkdtemp(prefix=f".{prefix.name}.", dir=prefix.parent))
    try:
        (fresh / "lib").mkdir()
        (fresh / MARKER).write_text("made by ros2/build_interfaces.py; replaced by its next run\n")
        with tempfile.TemporaryDirectory() as work:
            for pkg in argv[1:]:
                build_package(pathlib.Path(pkg).resolve(), fresh, pathlib.Path(work))
        if prefix.exists():
            old = prefix.with_name(f".{prefix.name}.old")
            if (old / MARKER).is_file():
                shutil.rmtree(old)  # an earlier run's, stopped before it removed it
            prefix.rename(old)
            fresh.rename(prefix)
            shutil.rmtree(old)
        else:
            fresh.rename(prefix)
    finally:
        if fresh.exists():
            shutil.rmtree(fresh)
    print(f"build_interfaces: {', '.join(pathlib.Path(p).name for p in argv[1:])} in {prefix}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
