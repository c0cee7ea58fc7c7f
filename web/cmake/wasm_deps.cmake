# The Wasm build's dependencies, from the same Debian packages as the native build.
# find_package does not see host packages under Emscripten, and pointing it at /usr/include
# injects -isystem /usr/include (host libc headers) and breaks the build, so header-only
# Eigen, nlohmann_json and CLI11 come through a private include directory of links, GoogleTest
# from its packaged sources, and Dear ImGui 1.86 from the sources scripts/deps unpacks.
set(MAGCONE_WASM_INCLUDE ${CMAKE_BINARY_DIR}/wasm_include)
file(MAKE_DIRECTORY ${MAGCONE_WASM_INCLUDE})
foreach(pair "Eigen=/usr/include/eigen3/Eigen" "unsupported=/usr/include/eigen3/unsupported"
             "nlohmann=/usr/include/nlohmann" "stb=/usr/include/stb" "CLI=/usr/include/CLI")
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 name)
  list(GET pair 1 target)
  if(NOT EXISTS ${target})
    message(FATAL_ERROR "${target} is missing: run scripts/deps (libeigen3-dev, nlohmann-json3-dev, libstb-dev, libcli11-dev)")
  endif()
  if(NOT EXISTS ${MAGCONE_WASM_INCLUDE}/${name})
    file(CREATE_LINK ${target} ${MAGCONE_WASM_INCLUDE}/${name} SYMBOLIC)
  endif()
endforeach()

add_library(Eigen3::Eigen INTERFACE IMPORTED GLOBAL)
set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${MAGCONE_WASM_INCLUDE})
add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED GLOBAL)
set_target_properties(nlohmann_json::nlohmann_json PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${MAGCONE_WASM_INCLUDE})
add_library(CLI11::CLI11 INTERFACE IMPORTED GLOBAL)
set_target_properties(CLI11::CLI11 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${MAGCONE_WASM_INCLUDE})

# The core throws on bad input (caught by the CLI and the Lab): exceptions on everywhere.
add_compile_options(-fexceptions)
add_link_options(-fexceptions)

set(MAGCONE_IMGUI_DIR "${PROJECT_SOURCE_DIR}/build/_deps/imgui" CACHE PATH
    "Dear ImGui 1.86 sources (scripts/deps unpacks Debian's source package here)")
if(NOT EXISTS ${MAGCONE_IMGUI_DIR}/imgui.cpp)
  message(FATAL_ERROR "Dear ImGui sources not found in ${MAGCONE_IMGUI_DIR}: run scripts/deps")
endif()
add_library(magcone_imgui STATIC
  ${MAGCONE_IMGUI_DIR}/imgui.cpp ${MAGCONE_IMGUI_DIR}/imgui_draw.cpp
  ${MAGCONE_IMGUI_DIR}/imgui_tables.cpp ${MAGCONE_IMGUI_DIR}/imgui_widgets.cpp
  ${MAGCONE_IMGUI_DIR}/backends/imgui_impl_glfw.cpp ${MAGCONE_IMGUI_DIR}/backends/imgui_impl_opengl3.cpp)
target_include_directories(magcone_imgui SYSTEM PUBLIC ${MAGCONE_IMGUI_DIR} ${MAGCONE_IMGUI_DIR}/backends)
# ImGui 1.86 picks GLES 2 under Emscripten unless told otherwise; WebGL 2 is GLES 3.
target_compile_definitions(magcone_imgui PUBLIC IMGUI_IMPL_OPENGL_ES3)
target_compile_options(magcone_imgui PRIVATE -w)
target_link_options(magcone_imgui INTERFACE -sUSE_GLFW=3)

set(MAGCONE_GTEST_DIR /usr/src/googletest/googletest CACHE PATH "GoogleTest sources (googletest package)")
if(MAGCONE_BUILD_TESTS)
  if(NOT EXISTS ${MAGCONE_GTEST_DIR}/src/gtest-all.cc)
    message(FATAL_ERROR "GoogleTest sources not found in ${MAGCONE_GTEST_DIR}: run scripts/deps (googletest)")
  endif()
  add_library(magcone_gtest STATIC ${MAGCONE_GTEST_DIR}/src/gtest-all.cc ${MAGCONE_GTEST_DIR}/src/gtest_main.cc)
  target_include_directories(magcone_gtest SYSTEM PUBLIC ${MAGCONE_GTEST_DIR}/include)
  target_include_directories(magcone_gtest PRIVATE ${MAGCONE_GTEST_DIR})
  target_compile_options(magcone_gtest PRIVATE -w)
  add_library(GTest::gtest ALIAS magcone_gtest)
  add_library(GTest::gtest_main INTERFACE IMPORTED GLOBAL)
endif()
