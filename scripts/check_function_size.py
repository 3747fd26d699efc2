#!/usr/bin/env python3
"""Lists the C++ functions longer than a limit (lines from the opening to the closing brace).

usage: check_function_size.py [--max N] PATH...   (folders are searched for .cpp and .h)

A function body is a '{' that follows a parameter list ')' (with optional qualifiers,
a trailing return type or a constructor's initializer list) at namespace or class
scope; lambdas and blocks inside a function count as part of it. Comments, string and
character literals are skipped. Exits 1 when a function is over the limit, 0 otherwise.
"""
import argparse
import re
import sys
from pathlib import Path


def blank_literals(src: str) -> str:
    """The source with comments and literals replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(src)

    def blank(a: int, b: int) -> None:
        out.append(re.sub(r"[^\n]", " ", src[a:b]))

    while i < n:
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
        elif re.match(r'R"([^(\s]*)\(', src[i:i + 20]):
            delim = re.match(r'R"([^(\s]*)\(', src[i:i + 20]).group(1)
            j = src.find(")" + delim + '"', i)
            j = n if j < 0 else j + len(delim) + 2
        elif src[i] in "\"'" and not (src[i] == "'" and i > 0 and src[i - 1].isalnum()):
            q, j = src[i], i + 1  # (a ' after a digit is a digit separator)
            while j < n and src[j] != q and src[j] != "\n":
                j += 2 if src[j] == "\\" else 1
            j += 1
        else:
            out.append(src[i])
            i += 1
            continue
        blank(i, j)
        i = j
    return "".join(out)


QUALIFIER = re.compile(r"(\bconst|\bnoexcept|\boverride|\bfinal|\bmutable|\bvolatile|&&|&|"
                       r"->\s*[\w:<>,*&\s]+)$")
NOT_FUNCTIONS = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype"}


def matching_open(head: str) -> int:
    """Index of the bracket that the last character of `head`, ')' or '}', closes."""
    close = head[-1]
    opener = "(" if close == ")" else "{"
    depth = 0
    for k in range(len(head) - 1, -1, -1):
        if head[k] == close:
            depth += 1
        elif head[k] == opener:
            depth -= 1
            if depth == 0:
                return k
    return -1


def opens_function(text: str, brace: int) -> str:
    """The function's name when the '{' at `brace` opens a function body, else ""."""
    head = text[max(0, brace - 4000):brace].rstrip()
    while (m := QUALIFIER.search(head)) is not None:
        head = head[:m.start()].rstrip()
    # Step back over a constructor's initializer list, "a_(x), b_{y}", to the parameters.
    while head.endswith(")") or head.endswith("}"):
        k = matching_open(head)
        if k < 0:
            return ""
        before = head[:k].rstrip()
        name = re.search(r"~?[A-Za-z_]\w*(\s*::\s*~?[A-Za-z_]\w*)*$", before)
        if not name or name.group(0) in NOT_FUNCTIONS:
            return ""
        pre = before[:name.start()].rstrip()
        if pre.endswith(",") or (pre.endswith(":") and not pre.endswith("::")):
            head = pre[:-1].rstrip()  # a member initializer: its constructor is further back
            continue
        return name.group(0) if head.endswith(")") else ""
    return ""


def long_functions(path: Path, limit: int):
    text = blank_literals(path.read_text(encoding="utf-8", errors="replace"))
    stack = []  # (position, name or "") of the open braces
    for m in re.finditer(r"[{}]", text):
        if m.group() == "{":
            inside = any(name for _, name in stack)
            stack.append((m.start(), "" if inside else opens_function(text, m.start())))
        elif stack:
            start, name = stack.pop()
            if name and not any(n for _, n in stack):
                first = text.count("\n", 0, start) + 1
                last = text.count("\n", 0, m.start()) + 1
                if last - first + 1 > limit:
                    yield first, last - first + 1, name


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=150, help="longest allowed body (lines)")
    ap.add_argument("paths", nargs="+")
    a = ap.parse_args()
    files = []
    for p in map(Path, a.paths):
        files += sorted(f for f in p.rglob("*") if f.suffix in (".cpp", ".h")) if p.is_dir() else [p]
    found = 0
    for f in files:
        for line, length, name in long_functions(f, a.max):
            print(f"{f}:{line}: {name} is {length} lines (limit {a.max})")
            found += 1
    print(f"check_function_size: {len(files)} files, {found} functions over {a.max} lines")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
