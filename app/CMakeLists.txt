if(MAGCONE_BUILD_CLI)
  add_executable(magcone-cli cli/main.cpp)
  target_link_libraries(magcone-cli PRIVATE magcone_io)
  target_compile_definitions(magcone-cli PRIVATE
    MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}" MAGCONE_VERSION="${PROJECT_VERSION}")
endif()
