# The estimator core: Eigen only, no UI, GL or platform headers.
file(GLOB MAGCONE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(magcone_core ${MAGCONE_CORE_SOURCES})
target_include_directories(magcone_core PUBLIC include)
target_link_libraries(magcone_core PUBLIC Eigen3::Eigen)

# JSON scenario I/O and CSV: its own small target (nlohmann_json).
add_library(magcone_io io/src/scenario_io.cpp io/src/csv.cpp)
target_include_directories(magcone_io PUBLIC io/include)
target_link_libraries(magcone_io PUBLIC magcone_core nlohmann_json::nlohmann_json)
