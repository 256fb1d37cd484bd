#!/usr/bin/env python3
"""Checks the shape of aftc's source tree (run by CTest as structure.source_tree).

  layering   common/<area> includes only areas below it:
               config < model < {design, runtime} < sim < study;  dds above runtime
             design and runtime never include each other; the run-time cores include no
             synthesis header.
  size       no file in common/ or components/ over 450 lines, no function over 80 lines
             (a function is counted from the line of its signature to its closing brace;
             bodies are found by brace matching outside comments, strings and characters).
  words      README.md, docs/, bench/*.md, common/, components/ and tests/ speak of aftc only:
             no words of the development process (the pattern WORDS below: work-item numbers,
             the word for a sign-off, the name of the development machine).

Usage: check_structure.py SOURCE_DIR   (exit 1 and one line per finding if anything is wrong)
       check_structure.py --self-test    (the checks find a planted violation of each rule)
"""
import pathlib
import re
import sys

MAX_FILE_LINES = 450
MAX_FUNCTION_LINES = 80
RANK = {"config": 0, "model": 1, "design": 2, "runtime": 2, "sim": 3, "study": 4, "dds": 3}
ALLOWED = {  # area -> areas it may include besides its own
    "config": set(), "model": {"config"}, "design": {"config", "model"},
    "runtime": {"config", "model"}, "sim": {"config", "model", "design", "runtime"},
    "study": {"config", "model", "design", "runtime", "sim"}, "dds": {"config", "model", "runtime"},
}
# Assembled from pieces so that this file does not match its own pattern.
WORDS = re.compile("iss" + r"ue [0-9]|" + "accep" + "tance|" + "this (2-core )?" + "vm", re.IGNORECASE)
CODE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|return|namespace|class|struct|enum|union)\b")


def strip_code(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j + 1])); i = j + 1
        else:
            out.append(c); i += 1
    # preprocessor lines are no part of a function's head
    return re.sub(r"(?m)^[ \t]*#.*$", lambda m: " " * len(m.group(0)), "".join(out))


def functions(text):
    """(name, first line, line count) of every function body at namespace or class level."""
    code = strip_code(text)
    found, stack, i = [], [], 0  # stack of (kind, start index)
    head_start = 0
    for i, c in enumerate(code):
        if c == "{":
            head = code[head_start:i]
            in_function = any(entry[0] == "function" for entry in stack)
            kind = "block"
            if not in_function:
                h = " ".join(head.split())
                if ")" in h and not CONTROL.match(h) and not re.search(r"=\s*$", h) and "(" in h:
                    kind = "function"
            stack.append((kind, i, head))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, start, head = stack.pop()
                if kind == "function":
                    # the signature starts at the first non-blank line of the head
                    sig_offset = start - len(head) + (len(head) - len(head.lstrip()))
                    first = code.count("\n", 0, sig_offset) + 1
                    last = code.count("\n", 0, i) + 1
                    name = re.findall(r"([~\w:]+)\s*\(", " ".join(head.split()))
                    found.append((name[0] if name else "?", first, last - first + 1))
            head_start = i + 1
        elif c == ";":
            head_start = i + 1
    return found


def main(src):
    root = pathlib.Path(src)
    problems = []
    for f in sorted((root / "common").glob("*/**/*")):
        if f.suffix not in CODE_SUFFIXES or "generated" in f.parts:
            continue
        area = f.relative_to(root / "common").parts[0]
        if area not in ALLOWED:
            continue
        for m in re.finditer(r'#include "aftc/(\w+)/', f.read_text()):
            other = m.group(1)
            if other != area and other not in ALLOWED[area]:
                problems.append(f"layering: {f.relative_to(root)} includes aftc/{other}/ ({area} may include {sorted(ALLOWED[area]) or 'nothing'})")
    for f in sorted((root / "common" / "runtime").rglob("*_core.*")):
        if re.search(r'#include "aftc/design/', f.read_text()):
            problems.append(f"layering: {f.relative_to(root)} includes a synthesis header")
    for top in ("common", "components"):
        for f in sorted((root / top).rglob("*")):
            if f.suffix not in CODE_SUFFIXES:
                continue
            text = f.read_text()
            lines = text.count("\n")
            if lines > MAX_FILE_LINES:
                problems.append(f"size: {f.relative_to(root)} has {lines} lines (at most {MAX_FILE_LINES})")
            for name, first, count in functions(text):
                if count > MAX_FUNCTION_LINES:
                    problems.append(f"size: {f.relative_to(root)}:{first} {name} has {count} lines (at most {MAX_FUNCTION_LINES})")
    word_files = [root / "README.md", *sorted((root / "docs").rglob("*")), *sorted((root / "bench").glob("*.md"))]
    for top in ("common", "components", "tests"):
        word_files += sorted((root / top).rglob("*"))
    for f in word_files:
        if not f.is_file() or f.suffix in {".png", ".pdf"}:
            continue
        for k, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            if WORDS.search(line):
                problems.append(f"words: {f.relative_to(root)}:{k}: {line.strip()[:100]}")
    for p in problems:
        print(p)
    longest = max(((c, f"{f.relative_to(root)}:{l} {n}") for top in ("common", "components")
                   for f in (root / top).rglob("*") if f.suffix in CODE_SUFFIXES
                   for n, l, c in functions(f.read_text())), default=(0, ""))
    print(f"structure: {len(problems)} problem(s); longest function {longest[0]} lines ({longest[1]})")
    return 1 if problems else 0


def self_test():
    """A small tree with one violation of each rule: each must be reported."""
    import contextlib, io, tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        (root / "README.md").write_text("aftc\n")
        (root / "docs").mkdir()
        (root / "docs" / "a.md").write_text("See " + "iss" + "ue 12 for this.\n")
        model = root / "common" / "model" / "src"
        model.mkdir(parents=True)
        body = "".join(f"  x += {k};\n" for k in range(MAX_FUNCTION_LINES))
        (model / "m.cpp").write_text('#include "aftc/sim/simulation.hpp"\n'
                                     "int f(int x) {\n" + body + "  return x;\n}\n"
                                     "int g(int x) { return x; }  // \"{\" in a comment\n")
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = main(str(root))
        text = out.getvalue()
        expected = ["layering: common/model/src/m.cpp includes aftc/sim/", "m.cpp:2 f has 83 lines", "words: docs/a.md:1"]
        missing = [e for e in expected if e not in text]
        if rc != 1 or missing or "g has" in text:
            print(text + f"self-test failed: rc {rc}, missing {missing}")
            return 1
    print("self-test: every planted violation found")
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
