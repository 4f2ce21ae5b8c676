# libFuzzer targets (preset `fuzz`, clang; tools/fuzz runs them): the loaders of every input
# file a user hands marblebot. The module libraries they link are built with
# -fsanitize=fuzzer-no-link,address,undefined (CMakeLists.txt, MARBLEBOT_FUZZ); the seed corpus
# of each target is tests/fuzz/<target>/.
foreach(target IN ITEMS map_loader config road_map open_loop fll)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_map_loader PRIVATE marblebot::map marblebot::core)
target_link_libraries(fuzz_config PRIVATE marblebot::core)
target_link_libraries(fuzz_road_map PRIVATE marblebot::learning marblebot::core)
target_link_libraries(fuzz_open_loop PRIVATE marblebot::control marblebot::core)
target_link_libraries(fuzz_fll PRIVATE marblebot::avoidance marblebot::core)
add_custom_target(fuzz_targets DEPENDS fuzz_map_loader fuzz_config fuzz_road_map fuzz_open_loop
                                       fuzz_fll)
