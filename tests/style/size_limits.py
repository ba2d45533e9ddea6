#!/usr/bin/env python3
"""Size limits of the library's sources (DEVELOPERS guide, issue 24): no function
over MAX_FUNCTION lines and no file over MAX_FILE lines in the folders given.

    tests/style/size_limits.py [--max-function N] [--max-file N] FOLDER...

Reads every *.cpp and *.hpp under each folder; prints one line per breach
("src/search/planner.cpp:120: function 'plan_checked' is 95 lines (limit 80)")
and exits 1, else prints a summary and exits 0. A function is a brace block at
namespace or class scope whose header has a parameter list (free functions,
member functions, constructors, lambdas initialising a namespace-scope variable),
measured from its header's first line to its closing brace; comments and string
literals are ignored when matching braces.
"""
import argparse
import pathlib
import re
import sys

SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum)\b")


def strip(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()):  # a digit separator (1'000)
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(name, first line, line count) of every function in C++ source `text`."""
    s = strip(text)
    # Preprocessor lines are not code for this purpose.
    s = re.sub(r"(?m)^[ \t]*#.*$", lambda m: " " * len(m.group(0)), s)
    found = []
    stack = []  # per open brace: True when it opens (or lies in) a function body
    header_start = 0
    for i, c in enumerate(s):
        if c == "{":
            in_function = bool(stack) and stack[-1]
            if in_function:
                stack.append(True)
            else:
                header = s[header_start:i]
                # NB: a template's parameter list (template <class F>) names no scope.
                bare = header
                for _ in range(3):
                    bare = re.sub(r"\btemplate\s*<[^<>]*>", " ", bare)
                is_function = ("(" in bare and not SCOPE_WORDS.search(bare.split("(")[0])) or \
                    re.search(r"\]\s*(\([^)]*\))?\s*(mutable\s*)?(->[^{]*)?$", header.strip()) is not None
                if is_function:
                    names = re.findall(r"([~\w:]+|operator\s*[^\s(]+)\s*\(", header)
                    name = names[0].strip() if names else "lambda"
                    first = s.count("\n", 0, header_start + len(header) - len(header.lstrip())) + 1
                    stack.append(True)
                    found.append([name, first, None, len(stack)])
                else:
                    stack.append(False)
            header_start = i + 1
        elif c == "}":
            if stack:
                depth = len(stack)
                stack.pop()
                for f in found:
                    if f[2] is None and f[3] == depth:
                        f[2] = s.count("\n", 0, i) + 1
            header_start = i + 1
        elif c == ";" and not (stack and stack[-1]):
            header_start = i + 1
    return [(name, first, last - first + 1) for name, first, last, _ in found if last is not None]


def self_test():
    """The checker catches what it must and nothing else, on made-up sources."""
    body = "\n".join(f"  x += {i};  // {{ not a brace" for i in range(79))
    ok = "int ok(int x) {\n" + "\n".join(body.splitlines()[:77]) + "\n  return x;\n}\n"  # 80 lines
    long = f"namespace n {{\ntemplate <class T>\nint too_long(T x) {{\n{body}\n  return x;\n}}\n}}\n"
    lam = "const auto table = [] {\n" + "\n".join("  int a = 0;" for _ in range(81)) + "\n}();\n"
    cls = "struct S {\n" + "\n".join(f"  int f{i}() const {{ return {i}; }}" for i in range(90)) + "\n};\n"
    want = {"ok": [], "too_long": ["too_long"], "lambda": ["lambda"], "class": []}
    for key, text in {"ok": ok, "too_long": long, "lambda": lam, "class": cls}.items():
        got = [name for name, _, count in functions(text) if count > 80]
        if got != want[key]:
            print(f"size_limits self-test: {key}: expected {want[key]} over 80 lines, got {got}", file=sys.stderr)
            return 1
    print("size_limits self-test: ok")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-function", type=int, default=80)
    ap.add_argument("--max-file", type=int, default=600)
    ap.add_argument("--self-test", action="store_true", help="check the checker on made-up sources")
    ap.add_argument("folders", nargs="*")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if not a.folders:
        ap.error("no folder given")
    breaches, files, funcs = [], 0, 0
    for folder in a.folders:
        root = pathlib.Path(folder)
        if not root.is_dir():
            print(f"size_limits: {folder}: not a folder", file=sys.stderr)
            return 2
        for path in sorted(list(root.rglob("*.cpp")) + list(root.rglob("*.hpp"))):
            text = path.read_text(encoding="utf-8")
            files += 1
            lines = text.count("\n") + (0 if text.endswith("\n") else 1)
            if lines > a.max_file:
                breaches.append(f"{path}:1: file is {lines} lines (limit {a.max_file})")
            for name, first, count in functions(text):
                funcs += 1
                if count > a.max_function:
                    breaches.append(f"{path}:{first}: function '{name}' is {count} lines (limit {a.max_function})")
    for b in breaches:
        print(b)
    if breaches:
        print(f"size_limits: {len(breaches)} over the limits in {', '.join(a.folders)}", file=sys.stderr)
        return 1
    print(f"size_limits: {files} files, {funcs} functions within {a.max_file} / {a.max_function} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
