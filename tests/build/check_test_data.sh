#!/usr/bin/env bash
# @brief The configure-time test-data check: it accepts the repository's tests/data and stops, with one line naming
# the file, at a missing manifest, a missing file or a damaged one. Usage: check_test_data.sh SOURCE_DIR
set -u
src=${1:?usage: check_test_data.sh SOURCE_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/check.cmake" <<CMAKE
include("$src/cmake/PomesegTestData.cmake")
pomeseg_check_test_data("\${DATA}")
CMAKE
status=0
run() { cmake -DDATA="$1" -P "$tmp/check.cmake" 2>&1; }
expect_fail() {  # DATA_DIR TEXT WHAT
  local out
  if out=$(run "$1"); then
    echo "FAIL: $3 was accepted"; status=1
  elif ! grep -qF -- "$2" <<<"$out"; then
    echo "FAIL: $3: the error does not say '$2':"; echo "$out"; status=1
  else
    echo "ok: $3 -> $(grep -F -- "$2" <<<"$out" | head -1 | sed 's/^ *//')"
  fi
}

if out=$(run "$src/tests/data"); then
  echo "ok: the repository's data passes ($(grep -o '[0-9]* test data files present' <<<"$out"))"
else
  echo "FAIL: the repository's own tests/data is refused:"; echo "$out"; status=1
fi

mkdir -p "$tmp/nomanifest"
expect_fail "$tmp/nomanifest" "test data manifest missing" "a folder without SHA256SUMS"

mkdir -p "$tmp/missing"
cp "$src/tests/data/SHA256SUMS" "$tmp/missing/"
expect_fail "$tmp/missing" "test data missing: $tmp/missing/" "a checkout without the data files"

mkdir -p "$tmp/damaged/uw-apple"
grep ' uw-apple/apple.pcd$' "$src/tests/data/SHA256SUMS" >"$tmp/damaged/SHA256SUMS"
head -c 1000 "$src/tests/data/uw-apple/apple.pcd" >"$tmp/damaged/uw-apple/apple.pcd"
expect_fail "$tmp/damaged" "test data damaged: $tmp/damaged/uw-apple/apple.pcd" "a truncated file"

printf 'not a manifest line\n' >"$tmp/nomanifest/SHA256SUMS"
expect_fail "$tmp/nomanifest" "malformed line" "a malformed manifest"
exit $status
