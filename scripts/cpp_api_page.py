#!/usr/bin/env python3
"""Writes the documentation site's C++ reference (Markdown, on standard output): per module of
cmake/modules.txt, each public header's file comment and its documented declarations (the
first line of each declaration after a /// comment, with that comment). The headers are the
reference; this page is generated from them by scripts/docs, never edited."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent


def modules():
    for line in (ROOT / "cmake" / "modules.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            yield line.split()[0]


def header_doc(path):
    """(file comment, [(declaration, comment)]) of one header."""
    lines = path.read_text().splitlines()
    file_comment, decls, comment = [], [], []
    in_file = False
    depth = 0
    for raw in lines:
        line = raw.strip()
        if line.startswith("/// \\file"):
            in_file = True
            continue
        if in_file:
            if line.startswith("///"):
                text = line[3:]
                file_comment.append(text[1:] if text.startswith(" ") else text)
                continue
            in_file = False
        if line.startswith("///"):
            comment.append(line[3:].strip())
            continue
        if comment and line and depth <= 1 and not line.startswith(("#", "//", "}")):
            decl = re.sub(r"\s*\{.*$", "", line).rstrip(";").strip()
            if decl:
                decls.append((decl, " ".join(comment)))
        comment = [] if line else comment
        depth += raw.count("{") - raw.count("}")
    return "\n".join(file_comment).strip(), decls


def main():
    out = ["# C++ API", "",
           "The library's public headers, `include/wristlab/<module>/`, module by module in the order of",
           "their include directions ({doc}`architecture`). Generated from the headers' comments by",
           "`scripts/cpp_api_page.py`; `find_package(wristlab)` and `wristlab::wristlab` give them to",
           "another CMake project (the README).", ""]
    for module in modules():
        folder = ROOT / "include" / "wristlab" / module
        headers = sorted(folder.glob("*.hpp")) if folder.is_dir() else []
        if not headers:
            continue
        out += [f"## {module}", ""]
        for h in headers:
            summary, decls = header_doc(h)
            out += [f"### {module}/{h.name}", "", summary or "(no file comment)", ""]
            if decls:
                out += ["```text"]
                for decl, comment in decls:
                    out += [f"/// {comment}" if len(comment) < 400 else f"/// {comment[:397]}...", decl, ""]
                out[-1:] = ["```", ""]
    print("\n".join(out))


if __name__ == "__main__":
    main()
