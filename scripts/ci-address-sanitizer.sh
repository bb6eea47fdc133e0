#!/usr/bin/env bash
# The AddressSanitizer + UndefinedBehaviorSanitizer build (build-asan/, `cmake --preset asan`: Debug at -O1) and the
# tests of what reads and writes users' files and serves the network: core, io (PCD, PLY, labels, SemanticKITTI,
# JSON, boxes, VOC / COCO, the memory ceiling), robot (mount files), session folders, annotation (label projects,
# exports), eval, and devices (pomeseg-armd's protocol, server and client). Any report fails the run. CI runs this
# subset (about 10 min from nothing on 2 cores) to stay inside its time; `ctest --preset asan` runs every engine and
# CLI test (docs/reliability.md). Run by .ci/run after the main suite.
set -euo pipefail
cd "$(dirname "$0")/.."
programs=(engine_core_tests engine_io_tests engine_robot_tests engine_session_tests engine_annotation_tests
  engine_eval_tests engine_devices_tests)
cmake --preset asan
cmake --build --preset asan --target "${programs[@]}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for program in "${programs[@]}"; do
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer: $program"
  SECONDS=0
  build-asan/bin/"$program" --gtest_brief=1
  echo "== $program: clean in ${SECONDS} s"
done
