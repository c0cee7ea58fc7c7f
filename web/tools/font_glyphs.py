#!/usr/bin/env python3
"""The characters the lab can show, for the page's font subset (web/CMakeLists.txt).

usage: font_glyphs.py OUT.txt SOURCE...   (files or folders: *.cpp, *.hpp, *.json in them)

Writes one U+XXXX per line (pyftsubset --unicodes-file): printable ASCII, Latin-1 (the
degree sign, micro, the section signs of numbers a user types), the Ukrainian and Russian
Cyrillic letters (so every Ukrainian text renders, also ones a translation adds later), and
every other character that occurs in the given sources: the panels' strings, the settings'
descriptions, the presets and the lessons in both languages. A character the page is not
shipped is drawn as ImGui's fallback glyph, so the subset must be made from every source the
lab's text comes from.
"""
import json
import os
import sys

EXTENSIONS = (".cpp", ".hpp", ".h", ".json")


def sources(paths):
    for p in paths:
        if os.path.isdir(p):
            for d, _, files in os.walk(p):
                for f in sorted(files):
                    if f.endswith(EXTENSIONS):
                        yield os.path.join(d, f)
        elif os.path.isfile(p):
            yield p
        else:
            sys.exit(f"font_glyphs.py: {p}: no such file or folder")


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: font_glyphs.py OUT.txt SOURCE...")
    out, paths = sys.argv[1], sys.argv[2:]
    codes = set(range(0x20, 0x7F)) | set(range(0xA0, 0x100)) | set(range(0x400, 0x460)) | {0x490, 0x491}
    for f in sources(paths):
        with open(f, encoding="utf-8") as h:
            text = h.read()
        # JSON escapes (\u0456) name characters too.
        if f.endswith(".json"):
            def walk(v):
                if isinstance(v, str):
                    yield v
                elif isinstance(v, dict):
                    for k, x in v.items():
                        yield k
                        yield from walk(x)
                elif isinstance(v, list):
                    for x in v:
                        yield from walk(x)
            try:
                text += "".join(walk(json.loads(text)))
            except ValueError as e:
                sys.exit(f"font_glyphs.py: {f}: not JSON: {e}")
        codes |= {ord(c) for c in text if ord(c) > 0x7E and c.isprintable()}
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as h:
        for c in sorted(codes):
            h.write("U+%04X\n" % c)


if __name__ == "__main__":
    main()
