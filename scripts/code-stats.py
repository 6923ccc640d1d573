#!/usr/bin/env python3
"""Size figures of the code base, as Markdown: files, lines and comment share per module (each
folder of src/ and of tests/), the largest source files, and the README's length.

    scripts/code-stats.py [REV] [--top N] [--file PATH]...

REV (a commit, tag or branch; default: the work tree) is read through git, so two revisions are
compared from one checkout: `scripts/code-stats.py 924286a` and `scripts/code-stats.py HEAD`.
A comment line is one whose first non-blank characters are `//` or that lies inside `/* */`;
blank lines count as neither code nor comment. Only C++ sources (.h .cpp .hpp .inl) count as
code; tests/ also lists its scripts (.sh .py) as files and lines.
"""
import argparse
import os
import subprocess
import sys
from collections import defaultdict

CXX = (".h", ".cpp", ".hpp", ".inl")
SCRIPTS = (".sh", ".py")


def repo_root():
    return subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                          check=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()


def list_files(root, rev):
    if rev is None:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=root,
                             capture_output=True, text=True, check=True).stdout
    else:
        out = subprocess.run(["git", "ls-tree", "-r", "--name-only", rev], cwd=root, capture_output=True,
                             text=True, check=True).stdout
    return [f for f in out.splitlines() if f]


def read(root, rev, path):
    if rev is None:
        full = os.path.join(root, path)
        if not os.path.isfile(full):
            return None
        with open(full, encoding="utf-8", errors="replace") as f:
            return f.read()
    return subprocess.run(["git", "show", f"{rev}:{path}"], cwd=root, capture_output=True, check=True).stdout.decode(
        "utf-8", "replace")


def count(text):
    """(lines, blank, comment) of C++ text."""
    lines = blank = comment = 0
    in_block = False
    for line in text.splitlines():
        lines += 1
        s = line.strip()
        if not s:
            blank += 1
            continue
        if in_block:
            comment += 1
            if "*/" in s:
                in_block = False
            continue
        if s.startswith("//"):
            comment += 1
        elif s.startswith("/*"):
            comment += 1
            in_block = "*/" not in s[2:]
    return lines, blank, comment


def module_of(path):
    parts = path.split("/")
    if parts[0] not in ("src", "tests"):
        return None
    if len(parts) == 2:
        return parts[0] + "/"  # files at the top of src/ or tests/
    return parts[0] + "/" + parts[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rev", nargs="?", default=None)
    ap.add_argument("--top", type=int, default=12)
    ap.add_argument("--file", action="append", default=[], help="also give this file's lines and comment share")
    args = ap.parse_args()
    root = repo_root()
    files = list_files(root, args.rev)
    stats = defaultdict(lambda: [0, 0, 0, 0, 0])  # files, lines, blank, comment, script lines
    largest = []
    for f in files:
        m = module_of(f)
        if m is None or "/web/" in f or "/data/" in f:
            continue
        ext = os.path.splitext(f)[1]
        if ext not in CXX and not (f.startswith("tests/") and ext in SCRIPTS):
            continue
        text = read(root, args.rev, f)
        if text is None:
            continue
        n, b, c = count(text) if ext in CXX else (len(text.splitlines()), 0, 0)
        st = stats[m]
        st[0] += 1
        if ext in CXX:
            st[1] += n
            st[2] += b
            st[3] += c
            largest.append((n, f, c, n - b))
        else:
            st[4] += n

    label = args.rev or "work tree"
    print(f"## Code size at {label}\n")
    print("| module | files | C++ lines | comment share | script lines |")
    print("|---|---:|---:|---:|---:|")
    totals = {"src": [0, 0, 0, 0, 0], "tests": [0, 0, 0, 0, 0]}
    for m in sorted(stats):
        f, n, b, c, s = stats[m]
        share = f"{100.0 * c / (n - b):.1f}%" if n - b else "-"
        print(f"| `{m}` | {f} | {n} | {share} | {s or ''} |")
        t = totals[m.split("/")[0]]
        for i, v in enumerate((f, n, b, c, s)):
            t[i] += v
    for k, (f, n, b, c, s) in totals.items():
        share = f"{100.0 * c / (n - b):.1f}%" if n - b else "-"
        print(f"| **{k}/ total** | {f} | {n} | {share} | {s or ''} |")
    print(f"\nComment share: comment lines over non-blank lines (pbrt-v4 is about 7%).\n")
    print(f"### The {args.top} largest C++ files\n")
    print("| file | lines | comment share |")
    print("|---|---:|---:|")
    for n, f, c, nonblank in sorted(largest, reverse=True)[: args.top]:
        print(f"| `{f}` | {n} | {100.0 * c / nonblank:.1f}% |" if nonblank else f"| `{f}` | {n} | - |")
    over = [(n, f) for n, f, _, _ in largest if n > 500 and f.startswith("src/")]
    print(f"\nsrc/ files over 500 lines: {len(over)}" + (": " + ", ".join(f"`{f}` ({n})" for n, f in sorted(over, reverse=True)) if over else ""))
    for f in args.file:
        text = read(root, args.rev, f) if f in files else None
        if text is None:
            print(f"\n`{f}`: not in {label}")
            continue
        n, b, c = count(text)
        print(f"\n`{f}`: {n} lines, comment share {100.0 * c / max(1, n - b):.1f}%")
    readme = read(root, args.rev, "README.md")
    if readme is not None:
        print(f"\nREADME.md: {len(readme.splitlines())} lines")
    docs = [f for f in files if f.startswith("docs/") and f.endswith(".md")]
    doc_lines = sum(len((read(root, args.rev, f) or "").splitlines()) for f in docs)
    print(f"docs/*.md: {len(docs)} pages, {doc_lines} lines")
    if "CONTRIBUTING.md" in files:
        print(f"CONTRIBUTING.md: {len((read(root, args.rev, 'CONTRIBUTING.md') or '').splitlines())} lines")


if __name__ == "__main__":
    sys.exit(main())
