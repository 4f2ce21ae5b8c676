# libFuzzer targets (preset `fuzz`, clang; tools/fuzz runs them): the loaders of every input
# file a user hands marblebot. The module libraries they link are built with
# -fsanitize=fuzzer-no-link,address,undefined (CMakeLists.txt, MARBLEBOT_FUZZ); the seed corpus
# of each target is tests/fuzz/<target>/.
include(targets.cmake)
foreach(target IN LISTS MARBLEBOT_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  marblebot_fuzz_link(fuzz_${target} ${target})
  list(APPEND fuzz_executables fuzz_${target})
endforeach()
add_custom_target(fuzz_targets DEPENDS ${fuzz_executables})
