#!/usr/bin/env python3
"""Every reference from the docs into the repository resolves.

usage: links_test.py SOURCE_DIR

Checked in README.md and docs/*.md:
  - a relative link [text](path#anchor): the file exists, and the anchor is a heading of
    the target page (GitHub's heading ids);
  - a link whose text names a function or type, [`Class::function`](path): the last name
    occurs in that file;
  - a reference `path:function` (e.g. `engine/run.cpp:run_scenario`): the file exists and
    the name occurs in it;
  - a path into the repository in a code span (`tests/engine/run_test.cpp`): it exists;
  - a member in a code span without a link (`Rig::set_step`): some source file holds
    both the class and the member name.
Exits 1 listing every broken reference with its page and line.
"""
import re
import sys
from pathlib import Path

TOP_FOLDERS = ("engine", "beamtire", "terrain", "contact", "integrators", "magicformula",
               "benchmarks", "tests", "examples", "scripts", "docs", ".ci")
LINK = re.compile(r"(?<!!)\[((?:[^\[\]]|\[[^\]]*\])*)\]\(([^)\s]+)\)")
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\n]+)`")
IDENT = re.compile(r"^~?[A-Za-z_]\w*(::~?[A-Za-z_]\w*)*(\(\))?$")


def heading_ids(page: Path) -> set:
    """The ids GitHub gives the headings of a page (duplicates get -1, -2, ...)."""
    ids, seen, fence = set(), {}, False
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fence = not fence
        if fence:
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", m.group(1))  # link text only
        slug = re.sub(r"[^\w\- ]", "", text.lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        ids.add(slug if n == 0 else f"{slug}-{n}")
    return ids


def names_in(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace")


def check_name(name: str, target: Path, where: str, errors: list) -> None:
    last = name.rstrip("()").split("::")[-1].lstrip("~")
    if not re.search(r"\b" + re.escape(last) + r"\b", names_in(target)):
        errors.append(f"{where}: `{name}` does not occur in {target.name}")


SOURCES: list = []  # texts of the C++ sources, read once


def sources(top: Path) -> list:
    if not SOURCES:
        for folder in TOP_FOLDERS[:6]:
            for f in sorted((top / folder).rglob("*")):
                if f.suffix in (".cpp", ".h"):
                    SOURCES.append(f.read_text(encoding="utf-8", errors="replace"))
    return SOURCES


def check_member(name: str, top: Path, where: str, errors: list) -> None:
    cls, member = name.rstrip("()").split("::")[-2:]
    words = [re.compile(r"\b" + re.escape(w.lstrip("~")) + r"\b") for w in (cls, member)]
    if not any(all(w.search(text) for w in words) for text in sources(top)):
        errors.append(f"{where}: `{name}`: no source file holds {cls} and {member}")


def check_page(page: Path, top: Path, errors: list) -> int:
    checked = 0
    fence = False
    for lineno, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("```"):
            fence = not fence
            continue
        if fence:
            continue
        where = f"{page.relative_to(top)}:{lineno}"
        links = [(m.group(1), m.group(2)) for m in LINK.finditer(line)]
        links += [("", m.group(1)) for m in IMAGE.finditer(line)]
        for text, target in links:
            if re.match(r"^[a-z]+:", target):  # http:, https:, mailto:
                continue
            file_part, _, anchor = target.partition("#")
            dest = page if not file_part else (page.parent / file_part).resolve()
            checked += 1
            if not dest.exists():
                errors.append(f"{where}: link to {target}: no such file")
                continue
            if anchor and dest.suffix == ".md" and anchor not in heading_ids(dest):
                errors.append(f"{where}: link to {target}: no heading with id '{anchor}'")
            code = re.fullmatch(r"`([^`]+)`", text.strip())
            if code and dest.is_file() and IDENT.match(code.group(1)):
                check_name(code.group(1), dest, where, errors)
        linked = {t for t, _ in links}
        for m in CODE.finditer(line):
            span = m.group(1).strip()
            if (re.fullmatch(r"[A-Z]\w*::~?[A-Za-z_]\w*(\(\))?", span)
                    and f"`{span}`" not in linked):
                checked += 1
                check_member(span, top, where, errors)
                continue
            ref = re.fullmatch(r"([\w./-]+\.\w+):(~?[A-Za-z_][\w:~]*)", span)
            if ref and ref.group(1).split("/")[0] in TOP_FOLDERS:
                checked += 1
                target = top / ref.group(1)
                if not target.is_file():
                    errors.append(f"{where}: `{span}`: no such file")
                else:
                    check_name(ref.group(2), target, where, errors)
                continue
            if (re.fullmatch(r"[\w.-]+(/[\w.-]+)+/?", span) and span.split("/")[0] in TOP_FOLDERS):
                checked += 1
                if not (top / span).exists():
                    errors.append(f"{where}: `{span}`: no such file or folder")
    return checked


def main() -> int:
    top = Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    pages = [top / "README.md"] + sorted((top / "docs").glob("*.md"))
    errors: list = []
    checked = sum(check_page(p, top, errors) for p in pages)
    for e in errors:
        print(e)
    print(f"links_test: {checked} references in {len(pages)} pages, {len(errors)} broken")
    if checked < 50:  # the docs link into the code throughout; far fewer means a parse bug
        print("links_test: suspiciously few references found")
        return 1
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
