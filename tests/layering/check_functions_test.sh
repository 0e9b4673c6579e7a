#!/usr/bin/env bash
# scripts/check_functions.py passes on the tree (no function over 80 lines, STYLE rule 12) and
# fails on a folder whose functions run longer, naming each with its length, and only them:
# an 81-line body (a lambda, strings with braces and a comment inside), an 80-line one, a
# constructor with initialisers, a member function in a class.
set -euo pipefail
src="$1"
py=python3
command -v python3 >/dev/null || py=/usr/bin/python3
"$py" "$src/scripts/check_functions.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/core"
body() {  # N lines of a function body (the braces' lines included)
  echo "  int x = 0;"
  for ((i = 3; i < $1; ++i)); do echo "  x += 1;  // { not a brace \"}\""; done
}
{
  echo 'int long_one(const std::function<bool()>& f) {'
  echo '  auto g = [&]() { return "}{"; };'
  body 80
  echo '}'
  echo 'int fits(int a) {'
  body 80
  echo '}'
  echo 'struct S {'
  echo '  S(int a) : a_(a) {'
  body 85
  echo '  }'
  echo '  void member() const {'
  body 90
  echo '  }'
  echo '  int a_;'
  echo '};'
} >"$tmp/core/long.cpp"
if out=$("$py" "$src/scripts/check_functions.py" "$tmp/core"); then
  echo "check_functions passed functions over 80 lines"; exit 1
fi
echo "$out"
grep -q 'long.cpp:1: long_one is 81 lines (over 80)' <<<"$out"
grep -q 'long.cpp:[0-9]*: S is 85 lines (over 80)' <<<"$out"
grep -q 'long.cpp:[0-9]*: member is 90 lines (over 80)' <<<"$out"
[ "$(wc -l <<<"$out")" -eq 3 ]  # not `fits`
echo "function length check: passes on the tree, names the three long functions and not the 80-line one"
