# A live board's serial port (libserialport-dev), natively: the CLI's serial commands and the
# app's live source.
if(NOT EMSCRIPTEN)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
  add_library(magcone_serial serial/src/serial_port.cpp)
  target_include_directories(magcone_serial PUBLIC serial/include)
  target_link_libraries(magcone_serial PUBLIC magcone_io PRIVATE PkgConfig::SERIALPORT)
  target_compile_definitions(magcone_serial PUBLIC MAGCONE_HAVE_SERIAL=1)
endif()

if(MAGCONE_BUILD_CLI)
  if(NOT EMSCRIPTEN)
    find_package(CLI11 2.1 CONFIG REQUIRED)  # libcli11-dev (the Wasm build: web/cmake/wasm_deps.cmake)
  endif()
  add_executable(magcone-cli cli/main.cpp cli/live_commands.cpp)
  target_link_libraries(magcone-cli PRIVATE magcone_io CLI11::CLI11)
  if(TARGET magcone_serial)
    target_link_libraries(magcone-cli PRIVATE magcone_serial)
  endif()
  target_compile_definitions(magcone-cli PRIVATE
    MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}" MAGCONE_VERSION="${PROJECT_VERSION}"
    MAGCONE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  if(EMSCRIPTEN)
    # Under node, with the host's file system (NODERAWFS): the same command line as native.
    target_link_options(magcone-cli PRIVATE -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1 -sEXIT_RUNTIME=1)
    # Binaryen inlines every function that has one caller, whatever its size: the step's
    # callees (both channels' predictions and updates, the sensors, the metrics) made three
    # functions of 18 KB each, and V8 compiles hot code again with TurboFan in node's compile
    # threads (CPU time the run pays), in a time that grows faster than a function's size.
    # With one-caller inlining up to 50 nodes, node's --trace-wasm-compilation-times sums
    # 0.20 s instead of 0.37 s over the tumble's 1.2 M steps; the step's speed and every
    # output (bit for bit) stay.
    target_link_options(magcone-cli PRIVATE -sBINARYEN_EXTRA_PASSES=--one-caller-inline-max-function-size=50)
  endif()
endif()

# The app-state layer (no GL, no ImGui): Lab, History, the embedded presets.
magcone_embed_json(MAGCONE_PRESETS_CPP preset ${MAGCONE_ASSETS_DIR}/scenarios MAGCONE_PRESET_ORDER magcone/lab/presets.hpp
                   magcone::lab EmbeddedPreset embedded_presets)
# The Ukrainian of the lab's texts (assets/i18n), for the panels and the Lab's messages.
magcone_embed_json(MAGCONE_CATALOGUES_CPP catalogue ${MAGCONE_ASSETS_DIR}/i18n MAGCONE_I18N_ORDER magcone/lab/i18n.hpp
                   magcone::lab EmbeddedCatalogue embedded_catalogues)
add_library(magcone_lab lab/src/lab.cpp lab/src/live_run.cpp lab/src/i18n.cpp lab/src/history.cpp lab/src/chi_square.cpp lab/src/filter_model.cpp lab/src/recording_run.cpp lab/src/lesson_mode.cpp lab/src/tuner.cpp ${MAGCONE_PRESETS_CPP} ${MAGCONE_CATALOGUES_CPP})
target_include_directories(magcone_lab PUBLIC lab/include)
target_link_libraries(magcone_lab PUBLIC magcone_io)

option(MAGCONE_BUILD_APP "Build the GUI app magcone (Dear ImGui, GLFW, OpenGL)" ON)
if(MAGCONE_BUILD_APP AND EMSCRIPTEN)
  # The web build compiles ImGui from source (web/cmake/wasm_deps.cmake); the page itself
  # is web/CMakeLists.txt, over the same panels.
  file(GLOB MAGCONE_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/src/*.cpp)
  add_library(magcone_gui ${MAGCONE_GUI_SOURCES})
  target_include_directories(magcone_gui PUBLIC gui/include)
  target_link_libraries(magcone_gui PUBLIC magcone_lab magcone_imgui)
elseif(MAGCONE_BUILD_APP)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  find_package(glfw3 3.3 REQUIRED)
  find_package(OpenGL REQUIRED)

  # The panels: ImGui only (no GLFW, no GL), so tests drive them with synthetic input.
  file(GLOB MAGCONE_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/src/*.cpp)
  add_library(magcone_gui ${MAGCONE_GUI_SOURCES})
  target_include_directories(magcone_gui PUBLIC gui/include)
  target_link_libraries(magcone_gui PUBLIC magcone_lab PkgConfig::IMGUI)

  add_executable(magcone main.cpp platform/platform_glfw.cpp platform/png.cpp platform/touch.cpp platform/touch_imgui.cpp)
  target_include_directories(magcone PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} /usr/include/imgui/backends)
  target_link_libraries(magcone PRIVATE magcone_gui glfw OpenGL::GL)
  # A live device (--serial, the port picker): live_app.cpp over the serial port.
  target_sources(magcone PRIVATE live_app.cpp)
  target_link_libraries(magcone PRIVATE magcone_serial)
  target_compile_definitions(magcone PRIVATE MAGCONE_VERSION="${PROJECT_VERSION}"
                             MAGCONE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
