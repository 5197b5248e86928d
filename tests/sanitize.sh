#!/usr/bin/env bash
# The sanitizer and fuzzing part of the test command: builds conav with clang-14 under
# AddressSanitizer and UndefinedBehaviorSanitizer (one build for both), runs the unit and
# service tests there (ctest label "unit"); builds the threaded layers' tests under
# ThreadSanitizer and runs them; then runs every libFuzzer target for a bounded
# time (CONAV_FUZZ_SECONDS each, default 10) from its seed corpus in tests/fuzz/corpus, and
# prints how many inputs each one ran. A crash stops it with the input that caused it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${CONAV_FUZZ_SECONDS:-10}
build=${CONAV_SANITIZE_BUILD:-build-asan}
fuzzers=(map_yaml_fuzz server_config_fuzz study_config_fuzz udp_datagram_fuzz stream_fuzz mcap_reader_fuzz
         ros2_cdr_fuzz)

# -O1 with line tables only: what the sanitizers' reports need, at half the compile time of
# a full debug build on this 2-core machine.
mkdir -p "$build"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCONAV_SANITIZE=address,undefined -DCONAV_FUZZ=ON -DCONAV_WERROR=OFF \
  -DCONAV_BUILD_BENCHMARKS=OFF > "$build/configure.log"
unit_tests=$(sed -nE 's/^conav_add_test\((conav_[a-z_]+_test)$/\1/p' \
  $(find tests -name CMakeLists.txt -not -path 'tests/integration/*' -not -path 'tests/deploy/*'))
# shellcheck disable=SC2086
cmake --build "$build" --target $unit_tests "${fuzzers[@]}"

# Third-party libraries (gRPC, Cyclone DDS, OMPL) keep process-lifetime state that LSan
# would report; leaks in our own code are found by the fuzzers, which check for them. Two at a
# time: unit tests time nothing, and the sanitized studies alone take a minute serially.
# The five longest studies (2 minutes of the 4 here, and the building's) run in the gcc suite
# only: every part they
# drive (planner, guidance, CBF, shield, pilots, trials) has its unit tests here, and the
# shorter studies (disagreeing pilots, the trap) still run under the sanitizers.
long_studies='^StudyTest\.(ClfCollidesSometimesClfCbfNever|TheLookaheadCbfKeepsTheUnicycleSafeWhereThePointModelDoesNot|TheShieldStopsAnAdversarialPilotFromDrivingIntoObstacles|SameSeedSameResultsWhateverTheThreads)$|^BuildingTest\.TheCbfKeepsTheRobotOffWallsAndPeopleWhereTheClfAloneHitsThem$'
# RSS under churn means nothing under ASan (its quarantine keeps freed memory): gcc and TSan run it.
# The allocation-counting tests replace operator new, which ASan's own new[] and nothrow new
# then mismatch (alloc-dealloc-mismatch in gRPC): gcc runs them.
not_under_asan="$long_studies|^SessionManagerLimitsTest\.ChurnWithADistinctTreePerSessionStaysUnderTheCacheBudget$|^CommandCostTest\."
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$build" -L unit -E "$not_under_asan" -j2 --output-on-failure

# ThreadSanitizer, a third build (clang-14), on the tests whose code runs threads of its own
# beside its callers': sessions, the planner pool, the leases, the store writer and the store
# back ends (SQLite, and PostgreSQL started by the test). gRPC is not built with TSan, so the
# service's tests stay with ASan: TSan cannot see the ordering gRPC's own threads give.
tsan_build=${CONAV_TSAN_BUILD:-build-tsan}
tsan_tests=(conav_session_test conav_store_test)
mkdir -p "$tsan_build"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$tsan_build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCONAV_SANITIZE=thread -DCONAV_WERROR=OFF -DCONAV_BUILD_BENCHMARKS=OFF > "$tsan_build/configure.log"
cmake --build "$tsan_build" --target "${tsan_tests[@]}"
for t in "${tsan_tests[@]}"; do
  # The allocation count needs an operator new of its own, which TSan's runtime takes: it runs
  # in the gcc and ASan suites.
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan_build/bin/$t" --gtest_brief=1 \
    --gtest_filter='-*AllocatesNothing*' || {
    echo "sanitize: ThreadSanitizer failed $t (its report is above)"
    exit 1
  }
  echo "tsan $t: no race"
done

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for f in "${fuzzers[@]}"; do
  mkdir -p "$work/$f"
  # New inputs go to the scratch corpus; the seeds in the repository are only read.
  "$build/bin/$f" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$work/$f-" \
    "$work/$f" "tests/fuzz/corpus/$f" > "$work/$f.log" 2>&1 || {
    cat "$work/$f.log"
    echo "sanitize: $f found a crash: its input is in the log above; add it as a regression test"
    exit 1
  }
  runs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$work/$f.log")
  echo "fuzz $f: $runs inputs in ${seconds} s, no crash"
done
