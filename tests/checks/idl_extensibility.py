#!/usr/bin/env python3
"""Fails if a type in idl/*.idl has no explicit extensibility annotation (@final, @appendable or
@mutable), or if one is not @final: nadc's policy (docs/TOPICS.md) is @final everywhere, which
is the encoding fastddsgen 2.3.0 generates for Fast DDS 2.9.1 whatever the annotation says.

Usage: idl_extensibility.py [IDL_DIR]     (default: the idl/ next to tests/)
       idl_extensibility.py --self-test    (unannotated and non-final types must be reported)
"""
import pathlib
import re
import sys
import tempfile

EXTENSIBILITY = ("@final", "@appendable", "@mutable")
POLICY = "@final"
# A type definition: struct, union, enum, bitmask or bitset with a body (not a forward
# declaration, not a typedef). Annotations may precede it on the same line or the lines above.
TYPE = re.compile(r"\b(struct|union|enum|bitmask|bitset)\s+(\w+)\s*(?::\s*[\w:]+\s*)?(?:switch\s*\([^)]*\)\s*)?\{")
ANNOTATION = re.compile(r"@\w+(?:\s*\([^)]*\))?")


def strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def check_text(name: str, text: str) -> list[str]:
    errors = []
    code = strip_comments(text)
    for match in TYPE.finditer(code):
        kind, type_name = match.groups()
        # The annotations right before the keyword: everything back to the previous ; { or }.
        start = max(code.rfind(c, 0, match.start()) for c in ";{}") + 1
        annotations = ANNOTATION.findall(code[start:match.start()])
        line = code.count("\n", 0, match.start()) + 1
        given = [a for a in annotations if a.split("(")[0].strip() in EXTENSIBILITY]
        if not given:
            errors.append(f"{name}:{line}: {kind} {type_name} has no explicit extensibility "
                          f"(one of {', '.join(EXTENSIBILITY)}; nadc uses {POLICY})")
        elif len(given) > 1:
            errors.append(f"{name}:{line}: {kind} {type_name} has {len(given)} extensibility "
                          f"annotations ({' '.join(given)})")
        elif given[0] != POLICY:
            errors.append(f"{name}:{line}: {kind} {type_name} is {given[0]}, the policy is "
                          f"{POLICY} (docs/TOPICS.md: a change is a new type on a new topic)")
    return errors


def check(idl_dir: pathlib.Path) -> tuple[list[str], int]:
    files = sorted(idl_dir.glob("*.idl"))
    errors = [] if files else [f"{idl_dir}: no .idl files"]
    types = 0
    for path in files:
        text = path.read_text(encoding="utf-8")
        types += len(TYPE.findall(strip_comments(text)))
        errors += check_text(path.name, text)
    return errors, types


def self_test() -> int:
    bad = {
        "plain.idl": "module m { struct A { long x; }; };",
        "enum.idl": "module m {\n@final\nstruct B { long x; };\nenum E { E0, E1 };\n};",
        "appendable.idl": "module m { @appendable struct C { @key long id; }; };",
        "twice.idl": "module m { @final @mutable struct D { long x; }; };",
        "comment.idl": "module m { // @final\nstruct F { long x; }; };",
    }
    good = "module m {\n@final\nstruct G {\n  @key unsigned long id;  // struct H { in a comment\n};\n" \
           "@final enum K { K0 };\n};"
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        (folder / "good.idl").write_text(good)
        errors, types = check(folder)
        if errors or types != 2:
            print("self-test: the annotated file was not clean:", errors, types)
            return 1
        for name, text in bad.items():
            (folder / name).write_text(text)
        errors, _ = check(folder)
        missed = [n for n in bad if not any(e.startswith(f"{n}:") for e in errors)]
        if missed or len(errors) != len(bad):
            print("self-test: expected one error per bad file, missed", missed, "got:",
                  *errors, sep="\n  ")
            return 1
    print(f"self-test: all {len(bad)} bad files reported, the annotated one passed")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    idl_dir = pathlib.Path(sys.argv[1] if len(sys.argv) > 1
                           else pathlib.Path(__file__).resolve().parents[2] / "idl")
    errors, types = check(idl_dir)
    for error in errors:
        print(error)
    if errors:
        print(f"idl_extensibility: {len(errors)} problem(s) in {idl_dir}")
        return 1
    print(f"idl_extensibility: all {types} types in {idl_dir} are explicitly {POLICY}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
