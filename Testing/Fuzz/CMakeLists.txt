# LeavenFuzz: random triangle soups and shapes with random parameters for every
# core sampler and the signed distance field (LeavenFuzz.cxx says what is
# checked). With Clang it is a libFuzzer target (-fsanitize=fuzzer; configure
# with LEAVEN_SANITIZE=address,undefined for the sanitizers too, the core then
# also gets the coverage instrumentation); with another compiler,
# FuzzDriver.cxx drives it with seeded random inputs. The test (label fuzz)
# runs it for LEAVEN_FUZZ_SECONDS.
set(LEAVEN_FUZZ_SECONDS 60 CACHE STRING "How long the fuzz test runs (seconds)")

include(CheckCXXSourceCompiles)
set(leaven_fuzz_libfuzzer OFF)
if (CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] LEAVEN_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  set(leaven_fuzz_libfuzzer ${LEAVEN_HAVE_LIBFUZZER})
endif ()

add_executable(LeavenFuzz LeavenFuzz.cxx)
target_link_libraries(LeavenFuzz PRIVATE Leaven::Core)
if (leaven_fuzz_libfuzzer)
  # The core's code gets libFuzzer's coverage instrumentation (without its
  # main), but not its comparison tracing, which took 40% of the time; the
  # fuzz target's own decoding keeps it.
  target_compile_options(LeavenCore PRIVATE -fsanitize=fuzzer-no-link -fno-sanitize-coverage=trace-cmp)
  target_compile_options(LeavenFuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(LeavenFuzz PRIVATE -fsanitize=fuzzer)
  # Inputs up to 512 bytes from the start (libFuzzer would begin at 4 and
  # grow the limit slowly, too slowly for a run of a minute).
  set(leaven_fuzz_arguments -seed=1 -timeout=120 -rss_limit_mb=4096 -max_len=512 -len_control=0
      "-max_total_time=${LEAVEN_FUZZ_SECONDS}")
  message(STATUS "Leaven: LeavenFuzz with libFuzzer")
else ()
  target_sources(LeavenFuzz PRIVATE FuzzDriver.cxx)
  set(leaven_fuzz_arguments -seed=1 "-max_total_time=${LEAVEN_FUZZ_SECONDS}")
  message(STATUS "Leaven: LeavenFuzz with the seeded random driver (no libFuzzer)")
endif ()

add_test(NAME Fuzz.Core COMMAND LeavenFuzz ${leaven_fuzz_arguments})
# A hang fails on the timeout: the run stops taking inputs after LEAVEN_FUZZ_SECONDS.
math(EXPR leaven_fuzz_timeout "${LEAVEN_FUZZ_SECONDS} * 3 + 300")
set_tests_properties(Fuzz.Core PROPERTIES LABELS "fuzz" TIMEOUT ${leaven_fuzz_timeout} ENVIRONMENT "LEAVEN_FUZZ_STATS=1")
