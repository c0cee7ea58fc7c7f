# The core's WMM2025 against an independent implementation: the npm package magvar 2.2.0,
# installed by scripts/deps into build/_deps/npm (ignored by git), run under node.
add_executable(magcone-wmm-dump dump.cpp)
target_link_libraries(magcone-wmm-dump PRIVATE magcone_core)

set(MAGCONE_NPM_MODULES "${PROJECT_SOURCE_DIR}/build/_deps/npm/node_modules"
    CACHE PATH "node_modules with magvar 2.2.0 and geomagnetism 0.2.0 (scripts/deps installs them)")
find_program(MAGCONE_NODE node)
if(MAGCONE_NODE)
  add_test(NAME wmm.oracle_magvar
           COMMAND ${MAGCONE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/compare.js $<TARGET_FILE:magcone-wmm-dump>
                   --node-modules ${MAGCONE_NPM_MODULES} --cof ${MAGCONE_ASSETS_DIR}/wmm/WMM2025.COF)
else()
  # No node: the test still exists and fails, saying what to do.
  add_test(NAME wmm.oracle_magvar
           COMMAND sh -c "echo 'wmm.oracle_magvar: node not found; run scripts/deps' >&2; exit 1")
endif()
set_tests_properties(wmm.oracle_magvar PROPERTIES LABELS wmm)
