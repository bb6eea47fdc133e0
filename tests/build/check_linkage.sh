#!/usr/bin/env bash
# @brief Fails if anything this project builds links libQt5, if pomeseg-cli links any Qt, or if
# the engine includes or references Qt. Usage: check_linkage.sh BUILD_DIR SOURCE_DIR
#        check_linkage.sh --self-test   (proves the check fails on a binary that does link Qt5)
set -u

is_elf() { [ "$(head -c 4 "$1" 2>/dev/null | od -An -c | tr -d ' ')" = "177ELF" ]; }

check_dir_for_qt5() {  # prints offenders, returns the number of ELF files checked via $checked
  local dir=$1 f
  while IFS= read -r f; do
    is_elf "$f" || continue
    checked=$((checked + 1))
    if ldd "$f" 2>/dev/null | grep -q 'libQt5'; then
      echo "FAIL: $f links Qt5: $(ldd "$f" | grep -o 'libQt5[A-Za-z]*' | sort -u | tr '\n' ' ')"
      status=1
    fi
  done < <(find "$dir" -type f \( -perm -u+x -o -name '*.so' -o -name '*.so.*' \) 2>/dev/null)
}

status=0
checked=0
if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  qt5lib=$(ls /usr/lib/x86_64-linux-gnu/libvtkGUISupportQt-9.1.so.* 2>/dev/null | head -n 1)
  [ -n "$qt5lib" ] || { echo "self-test: no Qt5-linked library found to test with"; exit 1; }
  cp "$qt5lib" "$tmp/libprobe.so"
  check_dir_for_qt5 "$tmp" >/dev/null
  if [ $status -eq 1 ] && [ $checked -eq 1 ]; then echo "self-test: a Qt5-linked library is detected"; exit 0; fi
  echo "self-test FAILED: the checker did not flag $qt5lib"; exit 1
fi

build=${1:?usage: check_linkage.sh BUILD_DIR SOURCE_DIR}
src=${2:?usage: check_linkage.sh BUILD_DIR SOURCE_DIR}
check_dir_for_qt5 "$build/bin"
check_dir_for_qt5 "$build/lib"
if [ "$checked" -lt 2 ]; then
  echo "FAIL: only $checked binaries found under $build/bin and $build/lib: nothing meaningful was checked"
  status=1
fi

cli="$build/bin/pomeseg-cli"
if [ ! -x "$cli" ]; then
  echo "FAIL: $cli not built"; status=1
elif ldd "$cli" | grep -q 'libQt'; then
  echo "FAIL: pomeseg-cli is engine-only but links Qt: $(ldd "$cli" | grep -o 'libQt[0-9A-Za-z]*' | sort -u | tr '\n' ' ')"
  status=1
fi

if grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](Q[A-Z][A-Za-z]*|Qt[A-Za-z]*/)' "$src/engine"; then
  echo "FAIL: engine/ includes Qt headers (above)"; status=1
fi
for lib in "$build"/lib/libpomeseg_*.a; do
  case "$(basename "$lib")" in libpomeseg_widgets*|libpomeseg_gui_app*|libpomeseg_*test*) continue ;; esac  # the GUI side
  if nm -C --undefined-only "$lib" 2>/dev/null | grep -qE '\bQ(String|Object|Widget|Core|Application|Byte)'; then
    echo "FAIL: $lib references Qt symbols"; status=1
  fi
done

[ $status -eq 0 ] && echo "ok: $checked binaries checked, none links Qt5; pomeseg-cli and engine are Qt-free"
exit $status
