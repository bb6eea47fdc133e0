#!/usr/bin/env bash
# @brief Fails if any file of the repository names the workspace folder beside it (the sibling "shared" folder of
# reference notes and real data): a user's clone has nothing beside it, so no test, build file or doc may read or cite
# it. Usage: check_stands_alone.sh SOURCE_DIR
#        check_stands_alone.sh --self-test   (proves the check flags such a reference)
set -u

# The pattern is assembled so that this script does not match itself.
name='sha''red'
pattern="\\.\\./${name}|${name}/(realdata|reference)"

offenders() {  # SOURCE_DIR: prints file:line of every reference, tracked files only when it is a Git checkout
  local src=$1
  if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$src" ls-files -z --cached --others --exclude-standard |
      (cd "$src" && xargs -0 grep -nIE "$pattern" -- 2>/dev/null)
  else
    grep -rnIE "$pattern" --exclude-dir=.git --exclude-dir='build*' "$src" 2>/dev/null
  fi
}

if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  mkdir -p "$tmp/docs"
  printf 'see ../%s/reference/notes.md\n' "$name" >"$tmp/docs/notes.md"
  printf 'nothing here\n' >"$tmp/README.md"
  found=$(offenders "$tmp")
  if [ "$(printf '%s\n' "$found" | grep -c 'notes.md:1:')" -eq 1 ]; then
    echo "self-test: a reference to the folder beside the repository is detected"; exit 0
  fi
  echo "self-test FAILED: the checker missed docs/notes.md (found: $found)"; exit 1
fi

src=${1:?usage: check_stands_alone.sh SOURCE_DIR}
found=$(offenders "$src")
if [ -n "$found" ]; then
  echo "FAIL: the repository must stand alone, but these lines name the folder beside it:"
  echo "$found"
  exit 1
fi
echo "ok: no file of $src names a folder outside the repository"
