#!/usr/bin/env python3
"""Functions over a length (STYLE rule 12: past about 80 lines, cut it).

scripts/check_functions.py [--max N] [DIR...]: prints `file:line: NAME is L lines (over N)` for
every function body in the project's .cpp files longer than N lines (default 80; the body from
its opening brace to its closing one, blank and comment lines included) and exits 1; silent
and 0 when none is. Lambdas count as part of the function around them; the tests are not
checked (a test is a list of assertions).
"""
import os
import re
import sys

FOLDERS = ['core', 'data', 'scene', 'model', 'train', 'infer', 'agent', 'eval', 'experiments',
           'bench', 'app']
HEAD = re.compile(r'([~\w:<>,\s\*&]+?)\(')  # a function's name before its parameter list


def strip(text):
    """The text with comments, strings and character literals blanked (lines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(')' + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j])); i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c and text[j] != '\n':
                j += 2 if text[j] == '\\' else 1
            out.append(' ' * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)


def name_before(s, brace):
    """The function's name: before the parameter list that closes last before `brace`."""
    lo = max(0, brace - 400)
    init = re.search(r'\)\s*:(?!:)[^;{}]*$', s[lo:brace])  # a constructor's initialisers
    close = lo + init.start() if init else s.rfind(')', 0, brace)
    depth, i = 0, close
    while i >= 0:
        depth += {')': 1, '(': -1}.get(s[i], 0)
        if depth == 0:
            break
        i -= 1
    m = re.search(r'([~\w:]+)\s*$', s[:max(i, 0)])
    return m.group(1) if m else '?'


def functions(text):
    """(name, first line, body lines) of each top-level function body."""
    s = strip(text)
    found, depth, i = [], 0, 0
    stack = []  # (kind, start index)
    while i < len(s):
        c = s[i]
        if c == '{':
            before = s[max(0, i - 400):i]
            head = before.rstrip()
            kind = 'block'
            if re.search(r'\)\s*(const|override|final|noexcept|mutable|->\s*[\w:<>&\*\s]+|\s)*$', head) \
                    and not re.search(r'\b(if|for|while|switch|catch)\s*\([^;{}]*\)\s*$', head) \
                    and not any(k == 'function' for k, _ in stack):
                kind = 'function'
            elif re.search(r'\)\s*:\s*[^;{}]*$', head) and not any(k == 'function' for k, _ in stack):
                kind = 'function'  # a constructor with its initialisers
            stack.append((kind, i))
        elif c == '}' and stack:
            kind, start = stack.pop()
            if kind == 'function':
                first = s.count('\n', 0, start) + 1
                last = s.count('\n', 0, i) + 1
                found.append((name_before(s, start), first, last - first + 1))
        i += 1
    return found


def main(argv):
    limit, dirs = 80, []
    it = iter(argv)
    for a in it:
        if a == '--max':
            limit = int(next(it))
        else:
            dirs.append(a)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    bad = 0
    for d in dirs or [os.path.join(root, f) for f in FOLDERS]:
        for base, _, files in os.walk(d):
            for f in sorted(files):
                if not f.endswith('.cpp'):
                    continue
                path = os.path.join(base, f)
                for name, line, length in functions(open(path, encoding='utf-8').read()):
                    if length > limit:
                        shown = os.path.relpath(path, root) if path.startswith(root) else path
                        print(f'{shown}:{line}: {name} is {length} lines (over {limit})')
                        bad = 1
    return bad


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
