#!/bin/sh
# The sanitizer trees of the test command (README, command 2):
#   build-tsan  ThreadSanitizer (gcc): the threading test (one model, 8 threads).
#   build-asan  AddressSanitizer + UndefinedBehaviorSanitizer (clang, with
#               libFuzzer coverage): the whole ctest suite but the tests listed
#               in ASAN_EXCLUDE below, then every fuzz target for FUZZ_SECONDS
#               seconds (scripts/fuzz.sh, default 15). One clang tree serves
#               both, so the sources are compiled once for the two; the gcc
#               tree (build/) is the one that checks the warnings.
# Exit status: non-zero on any sanitizer report, failed test or fuzz finding.
# docs/robustness.md has the details and the measured times.
set -eu
cd "$(dirname "$0")/.."
jobs="$(nproc)"

cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLUMB_SANITIZE=thread -DPLUMB_BUILD_BENCH=OFF >/dev/null
cmake --build build-tsan -j"$jobs" --target test_threads
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build-tsan/tests/abi/test_threads

# PLUMB_SANITIZE=address: -fsanitize=address,undefined with
# -fno-sanitize-recover=undefined (CMakeLists.txt), so a UBSan report aborts
# the test. -O1 is ASan's usual level (a quicker build, still fast to run).
# PLUMB_WERROR=OFF: clang's warnings differ from gcc's, which build/ checks.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLUMB_SANITIZE=address -DPLUMB_BUILD_BENCH=OFF \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPLUMB_BUILD_FUZZ=ON -DPLUMB_WERROR=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" >/dev/null
cmake --build build-asan -j"$jobs"

# Left out under ASan, and why (docs/robustness.md):
#  * Memory.RealTimeCallsNeverAllocate, Memory.EverythingGoesThroughTheHostAllocator,
#    Memory.FailingAllocatorGivesOutOfMemory: they check that the plugin routes
#    every allocation to the host's allocator; a sanitizer tree keeps the
#    sanitizer's allocator instead (plugin/CMakeLists.txt, plugin/abi/memory.cpp).
#  * RealTime.DynamicsAllocateNothing: it counts mallocs through
#    tests/abi/alloc_hooks.cpp, whose malloc replacement is off under ASan
#    (it would free ASan's blocks with glibc's free), so it would count nothing.
#  * install.out_of_tree: it builds hosts out of tree with the default compiler
#    and no sanitizer, which cannot load an ASan-instrumented plugin.
ASAN_EXCLUDE='^(Memory\.(RealTimeCallsNeverAllocate|EverythingGoesThroughTheHostAllocator|FailingAllocatorGivesOutOfMemory)|RealTime\.DynamicsAllocateNothing|install\.out_of_tree)$'
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j"$jobs" -E "$ASAN_EXCLUDE"

sh scripts/fuzz.sh "${FUZZ_SECONDS:-15}"
