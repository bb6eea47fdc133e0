#!/usr/bin/env bash
# The ThreadSanitizer build (build-tsan/, `cmake --preset tsan`) and the tests of the threaded parts: the Gibbs chains
# (segmentation), the Ranked planner's threads and cancellation (planning), pomeseg-armd's client threads (devices),
# the batch runner (batch) and the active scan with its streaming posterior (scan). Any report fails the run.
# Run by .ci/run after the main suite; docs/reliability.md gives its time.
set -euo pipefail
cd "$(dirname "$0")/.."
programs=(engine_segmentation_tests engine_planning_tests engine_devices_tests engine_batch_tests engine_scan_tests)
cmake --preset tsan
cmake --build --preset tsan --target "${programs[@]}"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
for program in "${programs[@]}"; do
  echo "== ThreadSanitizer: $program"
  SECONDS=0
  build-tsan/bin/"$program" --gtest_brief=1
  echo "== $program: clean in ${SECONDS} s"
done
