#!/usr/bin/env python3
"""Puts a section into bench/RESULTS.md between <!-- NAME:begin ... --> and <!-- NAME:end -->.

Usage: write_section.py RESULTS_MD NAME SCRIPT < section.md
The section (stdin) replaces the one already there, or is appended; the rest of the file stays.
"""
import re
import sys


def write_section(path, name, script, body):
    """Replaces (or appends) the section NAME of the markdown file PATH with BODY."""
    block = f"<!-- {name}:begin ({script}) -->\n{body.strip(chr(10))}\n<!-- {name}:end -->"
    try:
        text = open(path).read()
    except FileNotFoundError:
        text = "# aftc benchmark results\n"
    pattern = re.compile(rf"<!-- {re.escape(name)}:begin.*?<!-- {re.escape(name)}:end -->", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: block, text)
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(path, "w") as f:
        f.write(text)


def main():
    path, name, script = sys.argv[1:4]
    write_section(path, name, script, sys.stdin.read())
    return 0

if __name__ == "__main__":
    sys.exit(main())
