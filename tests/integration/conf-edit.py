#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# conf-edit FILE PATH=VALUE...: sets settings of a suspd configuration in place, for tests.
# Works on the shipped file's layout (one setting per line, "name = {" opening a group on its
# own line, "};" closing it): replaces an existing "key = ...;" at PATH, else adds it at the top
# of its group, else appends the groups at the end. VALUE is written as given (quote strings).
import re
import sys

path, edits = sys.argv[1], sys.argv[2:]
lines = open(path).read().split("\n")


def scan():
    """Yields (index, dotted path of the setting or group opened on this line, kind)."""
    stack = []
    depth_paren = 0
    for i, line in enumerate(lines):
        s = line.split("#", 1)[0].strip()
        if depth_paren:
            depth_paren += s.count("(") - s.count(")")
            continue
        m = re.match(r"^(\w+)\s*=\s*\{\s*$", s)
        if m:
            stack.append(m.group(1))
            yield i, ".".join(stack), "group"
            continue
        if re.match(r"^\}\s*;?\s*$", s):
            if stack:
                stack.pop()
            continue
        m = re.match(r"^(\w+)\s*=\s*\(", s)
        if m:
            depth_paren = s.count("(") - s.count(")")
            yield i, ".".join(stack + [m.group(1)]), "list"
            continue
        m = re.match(r"^(\w+)\s*=.*;", s)
        if m:
            yield i, ".".join(stack + [m.group(1)]), "setting"


for e in edits:
    key, value = e.split("=", 1)
    found = {p: (i, k) for i, p, k in scan()}
    if key in found and found[key][1] == "setting":
        i = found[key][0]
        indent = re.match(r"^\s*", lines[i]).group(0)
        lines[i] = f"{indent}{key.rsplit('.', 1)[-1]} = {value};"
        continue
    parts = key.split(".")
    for n in range(len(parts) - 1, 0, -1):
        parent = ".".join(parts[:n])
        if parent in found and found[parent][1] == "group":
            i = found[parent][0]
            text = parts[-1] + " = " + value + ";"
            for g in reversed(parts[n:-1]):
                text = f"{g} = {{ {text} }};"
            lines.insert(i + 1, "\t" * n + text)
            break
    else:
        text = parts[-1] + " = " + value + ";"
        for g in reversed(parts[:-1]):
            text = f"{g} = {{ {text} }};"
        lines.append(text)
open(path, "w").write("\n".join(lines))
