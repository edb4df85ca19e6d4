#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# conf-edit FILE PATH=VALUE...: sets settings of a suspd configuration in place, for tests.
# Works on the shipped file's layout (one setting per line, "name = {" opening a group on its
# own line, "};" closing it): replaces an existing "key = ...;" at PATH, else adds it at the top
# of its group, else adds the missing groups as blocks a later edit finds again. VALUE is
# written as given (quote strings).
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

    def block(names, depth):
        """The missing groups as multi-line blocks, so that the next edit's scan finds them."""
        pad = "\t" * depth
        if not names:
            return [f"{pad}{parts[-1]} = {value};"]
        return [f"{pad}{names[0]} = {{"] + block(names[1:], depth + 1) + [f"{pad}}};"]

    for n in range(len(parts) - 1, 0, -1):
        parent = ".".join(parts[:n])
        if parent in found and found[parent][1] == "group":
            i = found[parent][0]
            lines[i + 1 : i + 1] = block(parts[n:-1], n)
            break
    else:
        lines.extend(block(parts[:-1], 0))
open(path, "w").write("\n".join(lines))
