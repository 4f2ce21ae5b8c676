# The fuzz targets and the libraries each links: shared by the libFuzzer build (preset fuzz,
# tests/fuzz/CMakeLists.txt) and the corpus replay tests of the normal build (tests/).
set(MARBLEBOT_FUZZ_TARGETS map_loader config road_map open_loop fll carmen_log)
function(marblebot_fuzz_link executable target)
  set(libs_map_loader marblebot::map)
  set(libs_config "")
  set(libs_road_map marblebot::learning)
  set(libs_open_loop marblebot::control)
  set(libs_fll marblebot::avoidance)
  set(libs_carmen_log marblebot::localization)
  target_link_libraries(${executable} PRIVATE ${libs_${target}} marblebot::core)
endfunction()
