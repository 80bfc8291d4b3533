#!/usr/bin/env python3
"""Fails if a comment cites a section of docs/MODEL.md that the page does not have.

A citation is `docs/MODEL.md "Name"`, `docs/MODEL.md, "Name"` or `MODEL.md's "Name"`; it
matches a `## Name` heading of docs/MODEL.md, ignoring case.

Usage: model_sections.py [REPO_DIR]     (default: the repository of this script)
       model_sections.py --self-test    (a missing section must be reported)
"""
import pathlib
import re
import sys
import tempfile

CITATION = re.compile(r"MODEL\.md(?:'s|,)?\s+\"([^\"]+)\"")
HEADING = re.compile(r"^#{2,3}\s+(.+?)\s*$", re.M)
SOURCES = ("core", "services", "plant_sim", "clients", "tests", "bench", "deploy", "scripts",
           "README.md", "CONTRIBUTING.md", "docs")
SUFFIXES = {".hpp", ".cpp", ".h", ".sh", ".py", ".yaml", ".md", ".txt", ".idl"}


def check(repo: pathlib.Path) -> tuple[list[str], int]:
    model = repo / "docs" / "MODEL.md"
    if not model.is_file():
        return [f"{model}: missing"], 0
    sections = {h.lower() for h in HEADING.findall(model.read_text(encoding="utf-8"))}
    errors, cited = [], 0
    for top in SOURCES:
        base = repo / top
        files = [base] if base.is_file() else sorted(base.rglob("*")) if base.is_dir() else []
        for path in files:
            if (path.suffix not in SUFFIXES or not path.is_file() or "corpus" in path.parts
                    or path.parent.name == "checks"):
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace")
                                          .splitlines(), 1):
                for name in CITATION.findall(line):
                    cited += 1
                    if name.lower() not in sections:
                        errors.append(f"{path.relative_to(repo)}:{number}: cites docs/MODEL.md "
                                      f"\"{name}\", which has no such section")
    return errors, cited


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        repo = pathlib.Path(tmp)
        (repo / "docs").mkdir()
        (repo / "docs" / "MODEL.md").write_text("# M\n## Robot\n## Trace format\n")
        (repo / "core").mkdir()
        (repo / "core" / "a.hpp").write_text('// docs/MODEL.md "Robot", docs/MODEL.md "trace format"\n')
        if check(repo) != ([], 2):
            print("self-test: valid citations were reported:", check(repo))
            return 1
        (repo / "core" / "b.cpp").write_text("// see docs/MODEL.md's \"Gone section\"\n")
        errors, _ = check(repo)
        if len(errors) != 1 or "Gone section" not in errors[0]:
            print("self-test: the missing section was not reported:", errors)
            return 1
    print("self-test: a missing section is reported, existing ones pass")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1
                        else pathlib.Path(__file__).resolve().parents[2]).resolve()
    errors, cited = check(repo)
    for error in errors:
        print(error)
    if errors:
        return 1
    print(f"model_sections: all {cited} citations of docs/MODEL.md sections resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main())
