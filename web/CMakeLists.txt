# The page: app/main.cpp and the same panels, Lab and core as the native app, compiled to
# WebAssembly with the browser glue (src/web_glue.cpp) and the page (shell.html). Output in
# the build folder's web/: index.html, magcone.js, magcone.wasm, magcone.data (the font).
set(MAGCONE_FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
if(NOT EXISTS ${MAGCONE_FONT})
  message(FATAL_ERROR "${MAGCONE_FONT} is missing: run scripts/deps (fonts-dejavu-core)")
endif()
set(MAGCONE_WEB_OUT ${CMAKE_BINARY_DIR}/web)

add_executable(magcone-web ${PROJECT_SOURCE_DIR}/app/main.cpp ${PROJECT_SOURCE_DIR}/app/platform/platform_glfw.cpp
               ${PROJECT_SOURCE_DIR}/app/platform/png.cpp src/web_glue.cpp)
target_include_directories(magcone-web PRIVATE ${PROJECT_SOURCE_DIR}/app ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(magcone-web PRIVATE magcone_gui nlohmann_json::nlohmann_json)
target_compile_definitions(magcone-web PRIVATE MAGCONE_VERSION="${PROJECT_VERSION}")
# EM_ASM bodies are JavaScript: $0 and empty argument lists are not C++ lapses.
target_compile_options(magcone-web PRIVATE -Wno-dollar-in-identifier-extension -Wno-gnu-zero-variadic-macro-arguments)
set_target_properties(magcone-web PROPERTIES OUTPUT_NAME magcone SUFFIX ".js"
                      RUNTIME_OUTPUT_DIRECTORY ${MAGCONE_WEB_OUT})
target_link_options(magcone-web PRIVATE
  -sUSE_GLFW=3 -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2 -sALLOW_MEMORY_GROWTH=1
  -sEXPORTED_FUNCTIONS=_main,_malloc,_free,_magcone_load_scenario,_magcone_open_link,_magcone_load_recording,_magcone_notice,_magcone_scenario_json,_magcone_state_json
  -sEXPORTED_RUNTIME_METHODS=ccall,UTF8ToString,lengthBytesUTF8,stringToUTF8,FS
  # The font the native app reads, preloaded at the same path into the page's file system.
  --preload-file ${MAGCONE_FONT}@${MAGCONE_FONT})

# The page around the canvas, copied beside the module.
configure_file(shell.html ${MAGCONE_WEB_OUT}/index.html COPYONLY)
