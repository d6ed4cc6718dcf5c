#!/usr/bin/python3
"""Replaces the scene file reference table in README.md with `cosim scene-schema`.

Usage: tools/update_readme_schema.py [COSIM_BINARY]   (default build/cosim). The table
is the block of lines starting with "| key | type |" in the section "### Scene file
reference" (or the line SCHEMA_TABLE_PLACEHOLDER there)."""
import os
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build", "cosim")
table = subprocess.run([binary, "scene-schema"], check=True, capture_output=True, text=True).stdout.rstrip("\n")
path = os.path.join(root, "README.md")
lines = open(path).read().split("\n")
start = lines.index("### Scene file reference")
out, i, done = lines[: start + 1], start + 1, False
while i < len(lines):
    line = lines[i]
    if not done and (line == "SCHEMA_TABLE_PLACEHOLDER" or line.startswith("| key | type |")):
        out.extend(table.split("\n"))
        i += 1
        while line != "SCHEMA_TABLE_PLACEHOLDER" and i < len(lines) and lines[i].startswith("|"):
            i += 1
        done = True
        continue
    out.append(line)
    i += 1
if not done:
    sys.exit("README.md: no table or placeholder under '### Scene file reference'")
tmp = path + ".tmp"
open(tmp, "w").write("\n".join(out))
os.replace(tmp, path)
