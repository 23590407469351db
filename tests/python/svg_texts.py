"""The text of SVG files, as an SVG reader sees it: each file parsed as XML by xml.etree, its
root checked to be <svg>, and the content of every <text> element (its tspans joined, the
whitespace at the ends trimmed) written as JSON {file: [text, ...]}.

usage: svg_texts.py OUT.json FILE.svg...
Exit 0 when every file parses, 1 (with the parser's message) when one does not.
"""
import json
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"

out, files = sys.argv[1], sys.argv[2:]
texts = {}
for name in files:
    try:
        root = ET.parse(name).getroot()
    except ET.ParseError as e:
        print(f"svg_texts: {name}: not well-formed XML: {e}", file=sys.stderr)
        sys.exit(1)
    if root.tag != SVG + "svg":
        print(f"svg_texts: {name}: root element is {root.tag}, not svg", file=sys.stderr)
        sys.exit(1)
    found = []
    for t in root.iter(SVG + "text"):
        s = "".join(t.itertext()).strip()
        if s:
            found.append(s)
    texts[name] = found
with open(out, "w", encoding="utf-8") as f:
    json.dump(texts, f, ensure_ascii=False)
