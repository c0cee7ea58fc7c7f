# The estimator core: Eigen only, no UI, GL or platform headers.
add_library(magcone_core
  src/attitude.cpp
  src/cone.cpp
  src/estimator.cpp
  src/gravity_filter.cpp
  src/mag_filter.cpp
  src/metrics.cpp
  src/motion.cpp
  src/observability.cpp
  src/sensors.cpp
  src/settings.cpp
  src/settings_table.cpp
  src/simulation.cpp
  src/tuning.cpp)
target_include_directories(magcone_core PUBLIC include)
target_link_libraries(magcone_core PUBLIC Eigen3::Eigen)

# JSON scenario I/O and CSV: its own small target (nlohmann_json).
add_library(magcone_io io/src/scenario_io.cpp io/src/csv.cpp)
target_include_directories(magcone_io PUBLIC io/include)
target_link_libraries(magcone_io PUBLIC magcone_core nlohmann_json::nlohmann_json)
