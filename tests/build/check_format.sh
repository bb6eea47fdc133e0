#!/usr/bin/env bash
# @brief Fails if a C++ file of the repository differs from what .clang-format makes of it (clang-format 14, the
# Debian 12 package). Usage: check_format.sh SOURCE_DIR
#        check_format.sh --self-test   (proves the check flags a badly formatted file)
# Fix: git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -u

formatter=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$formatter" ]; then
  echo "FAIL: clang-format not found (scripts/setup-debian12.sh installs it)"; exit 1
fi

offenders() {  # SOURCE_DIR [files...]: prints every file whose formatting differs, with its first differing lines
  local src=$1 f found=0
  shift
  for f in "$@"; do
    if ! diff -q <("$formatter" --style=file:"$src/.clang-format" "$src/$f") "$src/$f" >/dev/null 2>&1; then
      echo "$f:"
      diff <("$formatter" --style=file:"$src/.clang-format" "$src/$f") "$src/$f" | head -6 | sed 's/^/    /'
      found=1
    fi
  done
  return $found
}

if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  cp "$(dirname "$0")/../../.clang-format" "$tmp/.clang-format"
  printf 'int   main( ){return 0;}\n' >"$tmp/bad.cpp"
  "$formatter" --style=file:"$tmp/.clang-format" "$tmp/bad.cpp" >"$tmp/good.cpp"
  if offenders "$tmp" good.cpp >/dev/null && ! offenders "$tmp" bad.cpp >/dev/null; then
    echo "self-test: a badly formatted file is detected, a good one passes"; exit 0
  fi
  echo "self-test FAILED"; exit 1
fi

src=${1:?usage: check_format.sh SOURCE_DIR}
if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git -C "$src" ls-files '*.cpp' '*.h')
else
  mapfile -t files < <(cd "$src" && find engine widgets app tests bench -name '*.cpp' -o -name '*.h' | sort)
fi
if [ "${#files[@]}" -lt 10 ]; then
  echo "FAIL: only ${#files[@]} C++ files found under $src: nothing meaningful was checked"; exit 1
fi
if ! out=$(offenders "$src" "${files[@]}"); then
  echo "FAIL: these files do not follow .clang-format (fix: git ls-files '*.cpp' '*.h' | xargs clang-format -i):"
  echo "$out"
  exit 1
fi
echo "ok: ${#files[@]} C++ files follow .clang-format ($("$formatter" --version | head -1))"
