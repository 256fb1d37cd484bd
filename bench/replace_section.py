#!/usr/bin/env python3
"""Replaces the section between "<!-- NAME:begin" and "<!-- NAME:end -->" of a Markdown file
with the contents of SECTION_FILE (appended when the file has no such section).

  replace_section.py NAME FILE SECTION_FILE"""
import re
import sys

name, out, sec = sys.argv[1], sys.argv[2], open(sys.argv[3]).read()
text = open(out).read()
pat = re.compile(r"<!-- " + re.escape(name) + r":begin.*?<!-- " + re.escape(name) + r":end -->\n", re.S)
text = pat.sub(lambda _: sec, text) if pat.search(text) else text.rstrip("\n") + "\n\n" + sec
open(out, "w").write(text)
