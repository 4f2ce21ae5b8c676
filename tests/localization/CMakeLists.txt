# localization module: motion model, likelihood field, the filter (with the simulator as ground
# truth), CARMEN log lines.
marblebot_test(localization_motion_model_test SOURCES motion_model_test.cpp
               LIBS marblebot::localization)
marblebot_test(localization_likelihood_field_test SOURCES likelihood_field_test.cpp
               LIBS marblebot::localization)
marblebot_test(localization_filter_test SOURCES monte_carlo_localizer_test.cpp
               LIBS marblebot::localization marblebot::sim marblebot::mission)
marblebot_test(localization_carmen_log_test SOURCES carmen_log_test.cpp
               LIBS marblebot::localization)
# The internal headers (motion model, likelihood field) are tested directly.
foreach(t localization_motion_model_test localization_likelihood_field_test)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/localization)
endforeach()
