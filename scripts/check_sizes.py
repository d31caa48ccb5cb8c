#!/usr/bin/env python3
"""Checks that no function in src/ or apps/ is longer than 100 lines and no source file longer
than 600 (ARCHITECTURE.md: functions short enough to read at once).

Functions are found by matching braces in the sources with comments and literals blanked out:
a brace at namespace or class scope that follows a parameter list (or a constructor's
initialiser list) opens a function body; everything inside it, lambdas included, counts
towards that function. Prints each offender as FILE:LINE and exits 1 when there is one."""
import pathlib
import re
import sys

MAX_FUNCTION_LINES = 100
MAX_FILE_LINES = 600
root = pathlib.Path(__file__).resolve().parent.parent


def blank_comments_and_literals(text):
    """The text with comments, string and character literals replaced by blanks (newlines
    kept, so line numbers stay)."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i) and re.match(r'R"[^(\s]*\(', text[i:]):
            delim = re.match(r'R"([^(\s]*)\(', text[i:]).group(1)
            j = text.find(")" + delim + '"', i)
            j = n if j < 0 else j + len(delim) + 2
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif text[i] in "\"'" and not (text[i] == "'" and i > 0 and text[i - 1].isalnum()):
            quote, j = text[i], i + 1
            while j < n and text[j] != quote and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(quote * 2)
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;{}()]*$|extern\s*\"\"\s*$")
BODY = re.compile(r"\)\s*(const|noexcept|override|final|mutable|\s)*(->\s*[\w:<>,\s*&]+)?$|"
                  r"\)\s*:\s*[^;{}]*$")


def long_functions(path):
    lines = blank_comments_and_literals(path.read_text()).split("\n")
    stack, found = [], []  # stack: "scope", "block" or the first line of a function body
    for number, line in enumerate(lines, 1):
        for m in re.finditer(r"[{}]", line):
            if m.group() == "}":
                opened = stack.pop() if stack else "block"
                if isinstance(opened, int) and number - opened + 1 > MAX_FUNCTION_LINES:
                    found.append((opened, number - opened + 1))
                continue
            if any(isinstance(e, int) for e in stack):
                stack.append("block")
                continue
            before = " ".join(l.strip() for l in lines[max(0, number - 4):number - 1])
            context = (before + " " + line[:m.start()].strip()).strip()
            context = context[context.rfind("}") + 1:] if "}" in context else context
            context = context[context.rfind(";") + 1:] if ";" in context else context
            if SCOPE.search(context):
                stack.append("scope")
            elif BODY.search(context):
                stack.append(number)
            else:
                stack.append("block")
    return found


def main():
    bad = []
    for folder in ("src", "apps"):
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".h"):
                continue
            rel = path.relative_to(root)
            count = path.read_text().count("\n")
            if count > MAX_FILE_LINES:
                bad.append(f"{rel}: {count} lines (at most {MAX_FILE_LINES} a file)")
            for line, length in long_functions(path):
                bad.append(f"{rel}:{line}: a function of {length} lines "
                           f"(at most {MAX_FUNCTION_LINES})")
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
