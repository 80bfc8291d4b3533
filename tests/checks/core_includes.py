#!/usr/bin/env python3
"""Fails if anything under core/ includes more than the standard library, Eigen and core's own
headers, or if a core concern includes a concern that is not below it. The pure core has no
threads, clocks, files or console I/O either (STYLE.md's house rules): those standard headers
are refused too (in-memory <sstream> formatting is allowed).

The layers (core/CMakeLists.txt, docs/MODEL.md is the maths they implement):
    base ← robot, reference, health ← control ← record ← scenario
control uses robot and reference (not health); scenario uses everything. The DEPS of each
nadc_core_library() in core/CMakeLists.txt must stay within the same table.

Usage: core_includes.py [CORE_DIR]      (default: the core/ next to tests/)
       core_includes.py --self-test     (a tree with one violation of each kind must fail)
"""
import pathlib
import re
import sys
import tempfile

# What each concern may include (itself and everything below it).
ALLOWED = {
    "base": {"base"},
    "robot": {"base", "robot"},
    "reference": {"base", "reference"},
    "health": {"base", "health"},
    "control": {"base", "robot", "reference", "control"},
    "record": {"base", "robot", "reference", "control", "record"},
    "scenario": {"base", "robot", "reference", "health", "control", "record", "scenario"},
}

# The C++20 standard library headers (and the C headers of the C++ library).
STD_HEADERS = set("""
algorithm any array atomic barrier bit bitset cassert ccomplex cctype cerrno cfenv cfloat
charconv chrono cinttypes ciso646 climits clocale cmath codecvt compare complex concepts
condition_variable coroutine csetjmp csignal cstdarg cstdbool cstddef cstdint cstdio cstdlib
cstring ctgmath ctime cuchar cwchar cwctype deque exception execution filesystem format
forward_list fstream functional future initializer_list iomanip ios iosfwd iostream istream
iterator latch limits list locale map memory memory_resource mutex new numbers numeric
optional ostream queue random ranges ratio regex scoped_allocator semaphore set shared_mutex
source_location span sstream stack stdexcept stop_token streambuf string string_view
syncstream system_error thread tuple type_traits typeindex typeinfo unordered_map
unordered_set utility valarray variant vector version
""".split())

# Standard headers the pure core must not use: threads, clocks, files, console I/O, signals.
FORBIDDEN_STD = {
    "thread": "threads", "mutex": "threads", "shared_mutex": "threads",
    "condition_variable": "threads", "future": "threads", "semaphore": "threads",
    "latch": "threads", "barrier": "threads", "stop_token": "threads", "atomic": "threads",
    "execution": "threads", "chrono": "clocks", "ctime": "clocks", "iostream": "console I/O",
    "cstdio": "console and file I/O", "syncstream": "console I/O", "fstream": "file I/O",
    "filesystem": "file I/O", "csignal": "signals", "csetjmp": "non-local jumps",
}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
OWN = re.compile(r"^nadc/([a-z_]+)/[A-Za-z0-9_]+\.hpp$")


def concern_of(core: pathlib.Path, path: pathlib.Path) -> str:
    return path.relative_to(core).parts[0]


def check(core: pathlib.Path) -> list[str]:
    errors = []
    files = sorted(p for p in core.rglob("*") if p.suffix in (".hpp", ".cpp", ".h", ".cc"))
    if not files:
        return [f"{core}: no C++ files found (wrong folder?)"]
    for path in files:
        concern = concern_of(core, path)
        rel = path.relative_to(core.parent)
        if concern not in ALLOWED:
            errors.append(f"{rel}: '{concern}' is not a core concern of {sorted(ALLOWED)}")
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            bracket, name = match.groups()
            where = f"{rel}:{number}: #include {bracket}{name}"
            if bracket == "<":
                if name in FORBIDDEN_STD:
                    errors.append(f"{where}: {FORBIDDEN_STD[name]} have no place in the pure "
                                  "core (time and data come in as arguments)")
                    continue
                if name in STD_HEADERS or name.startswith("Eigen/"):
                    continue
                errors.append(f"{where}: neither the standard library nor Eigen")
                continue
            own = OWN.match(name)
            if not own:
                errors.append(f"{where}: a quoted include must be \"nadc/<concern>/<file>.hpp\"")
                continue
            target = own.group(1)
            if target not in ALLOWED:
                errors.append(f"{where}: '{target}' is not a core concern (core/ uses only "
                              "the standard library, Eigen and core's own headers)")
            elif not (core / target / "include" / name).is_file():
                errors.append(f"{where}: no such header under core/{target}/include")
            elif target not in ALLOWED[concern]:
                errors.append(f"{where}: core/{concern} may include only "
                              f"{sorted(ALLOWED[concern])} ('{target}' is not below it)")
    cmake = core / "CMakeLists.txt"
    if cmake.is_file():
        text = cmake.read_text(encoding="utf-8")
        for concern, deps in re.findall(r"nadc_core_library\((\w+)\s+DEPS\s+([^)]*?)(?:SOURCES|\))",
                                        text, re.S):
            for dep in re.findall(r"nadc_(\w+)", deps):
                if concern in ALLOWED and dep not in ALLOWED[concern]:
                    errors.append(f"core/CMakeLists.txt: nadc_{concern} depends on nadc_{dep}, "
                                  f"which is not below it")
    return errors


def self_test() -> int:
    """A tree with one violation of each kind: every one must be reported."""
    cases = {
        "robot/src/a.cpp": '#include <fastdds/dds/core/Entity.hpp>\n',
        "robot/src/b.cpp": '#include "nadc/control/c.hpp"\n',
        "base/include/nadc/base/d.hpp": '#include "nadc/dds/types.hpp"\n',
        "health/src/e.cpp": '#include "local.hpp"\n',
        "control/src/f.cpp": '#include "nadc/health/g.hpp"\n',
        "scenario/src/i.cpp": "#include <chrono>\n",
    }
    good = {"control/include/nadc/control/c.hpp": "#include <vector>\n#include <Eigen/Core>\n",
            "health/include/nadc/health/g.hpp": '#include "nadc/base/h.hpp"\n',
            "base/include/nadc/base/h.hpp": "#include <cmath>\n"}
    with tempfile.TemporaryDirectory() as tmp:
        core = pathlib.Path(tmp) / "core"
        for rel, text in good.items():
            (core / rel).parent.mkdir(parents=True, exist_ok=True)
            (core / rel).write_text(text)
        if check(core):
            print("self-test: a clean tree was reported:", check(core))
            return 1
        for rel, text in cases.items():
            (core / rel).parent.mkdir(parents=True, exist_ok=True)
            (core / rel).write_text(text)
        errors = check(core)
        missed = [rel for rel in cases if not any(e.startswith(f"core/{rel}:") for e in errors)]
        if missed or len(errors) != len(cases):
            print("self-test: expected one error per bad file, got:", *errors, sep="\n  ")
            return 1
    print(f"self-test: all {len(cases)} violations reported, the clean tree passed")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    core = pathlib.Path(sys.argv[1] if len(sys.argv) > 1
                        else pathlib.Path(__file__).resolve().parents[2] / "core").resolve()
    errors = check(core)
    for error in errors:
        print(error)
    if errors:
        print(f"core_includes: {len(errors)} problem(s) under {core}")
        return 1
    print(f"core_includes: {core} uses only the standard library, Eigen and its own lower layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
