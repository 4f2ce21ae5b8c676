# Monte Carlo localization (issue #5). Robot stack: never links sim.
marblebot_module(localization
  SOURCES monte_carlo_localizer.cpp particle_set.cpp global_search.cpp scan_fit.cpp
          likelihood_field.cpp motion_model.cpp carmen_log.cpp log_replay.cpp
  PUBLIC_DEPS marblebot::core marblebot::map)
