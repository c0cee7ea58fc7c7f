set(MAGCONE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings (../shared/data)")

if(EMSCRIPTEN)
  # The same unit, Lab and panel tests compiled to Wasm and run under node (the preset's
  # CMAKE_CROSSCOMPILING_EMULATOR), with the host's file system for the assets and goldens.
  file(GLOB MAGCONE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
  add_executable(magcone-tests ${MAGCONE_UNIT_TESTS})
  target_link_libraries(magcone-tests PRIVATE magcone_io GTest::gtest)
  target_compile_definitions(magcone-tests PRIVATE
    MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}"
    MAGCONE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    MAGCONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # GoogleTest's TYPED_TEST_SUITE takes an optional third argument; Clang flags its absence.
  target_compile_options(magcone-tests PRIVATE -Wno-gnu-zero-variadic-macro-arguments)
  add_executable(magcone-lab-tests app/test_lab.cpp app/test_lab_recording.cpp app/test_live_run.cpp)
  target_link_libraries(magcone-lab-tests PRIVATE magcone_lab GTest::gtest)
  target_compile_definitions(magcone-lab-tests PRIVATE MAGCONE_DEFAULT_DATA_DIR="${MAGCONE_DATA_DIR}")
  add_executable(magcone-gui-input-tests app/test_gui_input.cpp app/test_touch.cpp
                 ${PROJECT_SOURCE_DIR}/app/platform/touch.cpp ${PROJECT_SOURCE_DIR}/app/platform/touch_imgui.cpp)
  target_include_directories(magcone-gui-input-tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
  target_link_libraries(magcone-gui-input-tests PRIVATE magcone_gui GTest::gtest)
  foreach(t magcone-tests magcone-lab-tests magcone-gui-input-tests)
    target_link_options(${t} PRIVATE -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1 -sEXIT_RUNTIME=1)
    add_test(NAME wasm.${t} COMMAND ${t})
  endforeach()
  set_tests_properties(wasm.magcone-tests wasm.magcone-lab-tests wasm.magcone-gui-input-tests
                       PROPERTIES LABELS wasm TIMEOUT 600)

  # Native against Wasm, with the native build of the same tree (scripts/test builds it
  # first): the same numbers, and the CLI's speed ratio (a speed target: label bench, run by
  # scripts/bench; scripts/test runs only its smoke run, which asserts no time).
  set(MAGCONE_NATIVE_CLI "${PROJECT_SOURCE_DIR}/build/release/app/magcone-cli" CACHE FILEPATH
      "Native magcone-cli to compare the Wasm build with")
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME wasm.native_agreement
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/native_vs_wasm.py
                   ${MAGCONE_NATIVE_CLI} $<TARGET_FILE:magcone-cli> ${MAGCONE_ASSETS_DIR}/scenarios 2e-4)
  set_tests_properties(wasm.native_agreement PROPERTIES LABELS wasm TIMEOUT 300)
  add_test(NAME bench.wasm_cli_ratio
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/cli_speed_ratio.py
                   ${MAGCONE_NATIVE_CLI} $<TARGET_FILE:magcone-cli> 1.25)
  set_tests_properties(bench.wasm_cli_ratio PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 600)
  add_test(NAME smoke.wasm_cli_ratio
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/cli_speed_ratio.py
                   ${MAGCONE_NATIVE_CLI} $<TARGET_FILE:magcone-cli> - 100 1)
  set_tests_properties(smoke.wasm_cli_ratio PROPERTIES LABELS smoke TIMEOUT 120)

  # The page in headless chromium (web/tests/browser_test.mjs), screenshots in artifacts/.
  set(MAGCONE_NPM_DIR "${PROJECT_SOURCE_DIR}/build/_deps/npm/node_modules" CACHE PATH "npm packages (scripts/deps)")
  # Fingers (Chromium's touch emulation) at 390 x 844 (pixel ratio 3) and 820 x 1180 (2),
  # upright and on their side; a lesson by touch; a BROAD step on a page without its trial.
  foreach(t load resize slider link bad_link files recording no_webgl lesson lang touch_phone_portrait
          touch_phone_landscape touch_tablet_portrait touch_tablet_landscape touch_rotate touch_lesson recording_absent)
    add_test(NAME web.${t}
             COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/browser_test.mjs ${CMAKE_BINARY_DIR}/web
                     ${CMAKE_BINARY_DIR}/artifacts ${t})
    set_tests_properties(web.${t} PROPERTIES LABELS web TIMEOUT 300 RESOURCE_LOCK chromium SKIP_RETURN_CODE 77
                         ENVIRONMENT "NODE_PATH=${MAGCONE_NPM_DIR};MAGCONE_DATA=${MAGCONE_DATA_DIR}")
  endforeach()
  # The page's Web Serial path (web/src/serial.js, serial_glue.cpp) with a stand-in for the
  # browser's port, by mouse and by finger, and the button's text where Web Serial is absent.
  foreach(t stand_in touch no_serial insecure live)
    add_test(NAME web.serial_${t}
             COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/serial_test.mjs ${CMAKE_BINARY_DIR}/web ${CMAKE_BINARY_DIR}/artifacts ${t})
    set_tests_properties(web.serial_${t} PROPERTIES LABELS web TIMEOUT 180 RESOURCE_LOCK chromium
                         ENVIRONMENT "NODE_PATH=${MAGCONE_NPM_DIR}")
  endforeach()
  # web.serial_live ticks the live panel's "learn the soft iron" while the board rests (its
  # raw counts carry a 3 % soft iron) and checks each axis of the packet sent at the first
  # verdict against the 3-sigma stated then. Read in the page's bursts (about 100 ms apart)
  # the clock's stamps ride its step band for seconds, a gyro scale-factor error that the
  # live run's gyro model now holds (SampleClock::step_error_rms(), live_run.hpp); without
  # it 3 of 4 runs were 2.8-5.3 sigma off at that moment.
  # The page as scripts/site and scripts/serve make it (web/tools/site.py, with the recordings
  # of ../shared/data or MAGCONE_DATA when there): a BROAD step fetches its trial and runs by
  # touch there, and a first visit through scripts/serve's server (gzip) transfers at most
  # 1,000,000 bytes at desktop, phone and tablet sizes.
  add_test(NAME web.site
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/web/tools/site.py ${CMAKE_BINARY_DIR}/web
                   ${CMAKE_BINARY_DIR}/site --data ${MAGCONE_DATA_DIR})
  set_tests_properties(web.site PROPERTIES LABELS web TIMEOUT 300 FIXTURES_SETUP web_site)
  add_test(NAME web.touch_broad
           COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/browser_test.mjs ${CMAKE_BINARY_DIR}/site
                   ${CMAKE_BINARY_DIR}/artifacts touch_broad)
  add_test(NAME web.first_visit
           COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/first_visit.mjs ${CMAKE_BINARY_DIR}/site 1000000)
  set_tests_properties(web.touch_broad web.first_visit PROPERTIES LABELS web TIMEOUT 300 RESOURCE_LOCK chromium
                       SKIP_RETURN_CODE 77 FIXTURES_REQUIRED web_site ENVIRONMENT "NODE_PATH=${MAGCONE_NPM_DIR}")
  # The first frame's speed target (label bench, scripts/bench): the median of five first
  # visits at most 1.5 times that of a page drawing one WebGL 2 triangle, in turns.
  add_test(NAME bench.first_frame
           COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/first_visit.mjs ${CMAKE_BINARY_DIR}/site 1000000 --pairs 5
                   --max-ratio 1.5)
  set_tests_properties(bench.first_frame PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 600 FIXTURES_REQUIRED web_site
                       ENVIRONMENT "NODE_PATH=${MAGCONE_NPM_DIR}")
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and behaviour tests of the core and the JSON I/O, through their public headers.
file(GLOB MAGCONE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(magcone-tests ${MAGCONE_UNIT_TESTS})
target_link_libraries(magcone-tests PRIVATE magcone_io GTest::gtest GTest::gtest_main)
target_compile_definitions(magcone-tests PRIVATE
  MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}"
  MAGCONE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  MAGCONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(magcone-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_subdirectory(wmm)

# The page's link decoder (core/io link.cpp) against zlib as the encoder.
add_executable(magcone-link-decode web/link_decode.cpp)
target_link_libraries(magcone-link-decode PRIVATE magcone_io)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME web.link_oracle
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/link_oracle.py $<TARGET_FILE:magcone-link-decode>
                 ${MAGCONE_ASSETS_DIR}/scenarios)
set_tests_properties(web.link_oracle PROPERTIES LABELS unit)

# The page's server (web/tools/serve.py): gzip when accepted, the file as is otherwise,
# the right types, 404 outside its folder; and the font subset's glyph list.
add_test(NAME scripts.serve COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_serve.py
                                    ${PROJECT_SOURCE_DIR}/web/tools)
set_tests_properties(scripts.serve PROPERTIES LABELS scripts TIMEOUT 60)

# scripts/site's writer (web/tools/site.py) on a made-up page, lessons and data folder (it was
# in the tree without being run).
add_test(NAME scripts.site COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_site.py
                                   ${PROJECT_SOURCE_DIR}/web/tools/site.py)
set_tests_properties(scripts.site PROPERTIES LABELS scripts TIMEOUT 120)

# The phyphox experiment's QR code (scripts/phyphox-qr, docs/phyphox-qr.png).
add_test(NAME scripts.phyphox_qr
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_phyphox_qr.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/phyphox-qr)
set_tests_properties(scripts.phyphox_qr PROPERTIES LABELS scripts)

# scripts/deb-src-entry (scripts/deps) on made-up apt configurations.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME scripts.deb_src_entry
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_deb_src_entry.py
                 ${PROJECT_SOURCE_DIR}/scripts/deb-src-entry)
set_tests_properties(scripts.deb_src_entry PROPERTIES LABELS scripts)

# The method on the shared real recordings (skipped, with a message, when they are absent).
add_executable(magcone-data-tests data/test_real_data.cpp)
target_link_libraries(magcone-data-tests PRIVATE magcone_io GTest::gtest GTest::gtest_main)
target_compile_definitions(magcone-data-tests PRIVATE MAGCONE_DEFAULT_DATA_DIR="${MAGCONE_DATA_DIR}")
gtest_discover_tests(magcone-data-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS data)

# End-to-end tests of magcone-cli: the real binary, its exit codes and outputs.
file(GLOB MAGCONE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(MAGCONE_BUILD_CLI AND MAGCONE_CLI_TESTS)
  add_executable(magcone-cli-tests ${MAGCONE_CLI_TESTS})
  # magcone_lab: the lab's tuning against the binary's (test_cli_tuning.cpp).
  target_link_libraries(magcone-cli-tests PRIVATE magcone_io magcone_lab GTest::gtest GTest::gtest_main)
  target_compile_definitions(magcone-cli-tests PRIVATE
    MAGCONE_CLI_PATH="$<TARGET_FILE:magcone-cli>"
    MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}")
  add_dependencies(magcone-cli-tests magcone-cli)
  gtest_discover_tests(magcone-cli-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
  # Every lesson's checks, headless, in both languages: the paper's claims as the lessons
  # state them (the BROAD lesson replays ../shared/data when present, else skips saying so).
  foreach(lang en uk)
    add_test(NAME cli.lessons_check_${lang} COMMAND magcone-cli lessons check --lang ${lang})
    set_tests_properties(cli.lessons_check_${lang} PROPERTIES LABELS cli TIMEOUT 300
                         ENVIRONMENT "MAGCONE_DATA=${MAGCONE_DATA_DIR}")
  endforeach()
endif()

# A live board and a phone, end to end through magcone-cli (tests/live): a pseudo-terminal
# stands in for the board (MotionCal's Raw: lines, its calibration packet and echo), files
# written in phyphox's export layout (zip, folder, CSV) for the phone.
if(MAGCONE_BUILD_CLI)
  add_test(NAME live.serial_pty
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/live/test_serial_pty.py $<TARGET_FILE:magcone-cli>
                   ${CMAKE_CURRENT_BINARY_DIR}/live-serial)
  add_test(NAME live.phyphox_cli
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/live/test_phyphox_cli.py $<TARGET_FILE:magcone-cli>
                   ${CMAKE_CURRENT_BINARY_DIR}/live-phyphox)
  set_tests_properties(live.serial_pty live.phyphox_cli PROPERTIES LABELS cli TIMEOUT 120)
endif()

if(MAGCONE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(magcone-bench bench/bench_main.cpp)
  target_link_libraries(magcone-bench PRIVATE magcone_io benchmark::benchmark)
  # The speed targets are checked here (label bench, run by scripts/bench), not in timed
  # unit tests, and only for optimised builds. scripts/test excludes the label and runs the
  # smoke test instead: every benchmark once, briefly, printing its numbers, asserting none.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME bench.pipeline_target
             COMMAND magcone-bench --check "--benchmark_filter=BM_Pipeline|BM_Vqf" --benchmark_min_time=0.2
                     --benchmark_repetitions=5)
    add_test(NAME bench.replay_target
             COMMAND magcone-bench --check --benchmark_filter=BM_Replay --benchmark_min_time=0.2
                     --benchmark_repetitions=5)
    set_tests_properties(bench.pipeline_target bench.replay_target PROPERTIES LABELS bench RUN_SERIAL TRUE)
  endif()
  add_test(NAME smoke.bench COMMAND magcone-bench --benchmark_min_time=0.01)
  set_tests_properties(smoke.bench PROPERTIES LABELS smoke)
endif()

# The app: the Lab state layer without pixels, and the real ImGui panels driven by synthetic
# mouse and keyboard input (no GL context needed).
if(TARGET magcone_lab)
  add_executable(magcone-lab-tests app/test_lab.cpp app/test_lab_recording.cpp app/test_live_run.cpp)
  target_link_libraries(magcone-lab-tests PRIVATE magcone_lab GTest::gtest GTest::gtest_main)
  target_compile_definitions(magcone-lab-tests PRIVATE MAGCONE_DEFAULT_DATA_DIR="${MAGCONE_DATA_DIR}")
  gtest_discover_tests(magcone-lab-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
endif()
if(TARGET magcone_gui)
  add_executable(magcone-gui-input-tests app/test_gui_input.cpp app/test_lessons_gui.cpp app/test_tuning_gui.cpp
                 app/test_i18n.cpp app/test_touch.cpp
                 ${PROJECT_SOURCE_DIR}/app/platform/touch.cpp ${PROJECT_SOURCE_DIR}/app/platform/touch_imgui.cpp)
  target_include_directories(magcone-gui-input-tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
  target_link_libraries(magcone-gui-input-tests PRIVATE magcone_gui GTest::gtest GTest::gtest_main)
  # The catalogue test reads the app's sources for the texts they translate.
  target_compile_definitions(magcone-gui-input-tests PRIVATE MAGCONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(magcone-gui-input-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
endif()

# The real app under Xvfb: every preset and side tab renders without GL errors and the
# screenshot shows the panels (pixels checked by magcone-png-check); bad arguments, a bad
# scenario, an unwritable screenshot and a missing display give their exit codes.
if(TARGET magcone)
  find_program(XVFB_RUN xvfb-run)
  find_library(STB_LIBRARY stb REQUIRED)
  add_executable(magcone-png-check app/png_check.cpp)
  target_link_libraries(magcone-png-check PRIVATE ${STB_LIBRARY})
  set(MAGCONE_SHOTS_DIR ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
  set(headless ${CMAKE_CURRENT_SOURCE_DIR}/app/headless_test.sh)
  set(app $<TARGET_FILE:magcone>)
  set(gui_tests)
  macro(gui_render name)
    add_test(NAME gui.render.${name}
             COMMAND ${headless} render ${app} $<TARGET_FILE:magcone-png-check> ${MAGCONE_SHOTS_DIR} ${name} ${ARGN})
    list(APPEND gui_tests gui.render.${name})
  endmacro()
  macro(gui_expect name rc pattern)
    add_test(NAME gui.exit.${name} COMMAND ${headless} expect ${app} ${rc} ${pattern} ${ARGN})
    list(APPEND gui_tests gui.exit.${name})
  endmacro()
  foreach(preset ${MAGCONE_PRESET_ORDER})
    gui_render(${preset} --preset ${preset} --frames 30 --advance 20 --paused)
  endforeach()
  gui_render(tab_observability --preset tumble --frames 20 --advance 15 --paused --tab observability)
  gui_render(tab_filter --preset spin-x --frames 20 --advance 15 --paused --tab filter)
  gui_render(raw_cone --preset spin-x --frames 20 --advance 10 --paused --cone raw --set magnetometer.hard_iron_uT=[40,-30,20])
  gui_render(scenario_file --scenario ${MAGCONE_ASSETS_DIR}/scenarios/tumble.json --frames 20 --advance 30 --speed 5)
  gui_render(ui_scale --preset spin-x --frames 10 --advance 10 --paused --ui-scale 1.4)
  # A lesson step headless (the Lessons tab after its check's span), in both languages.
  gui_render(lesson_en --lesson rest-rank-3 --step 1 --frames 3)
  gui_render(lesson_uk --lesson level-turn --step 2 --lang uk --frames 3)
  # The whole UI in Ukrainian (the panels, the plots, the status bar).
  gui_render(lang_uk --preset tumble --frames 20 --advance 15 --paused --lang uk)
  gui_render(lang_uk_observability --preset spin-x --frames 20 --advance 15 --paused --lang uk --tab observability)
  # A real recording in the same panels (BROAD trial 33, a magnet attached), when the shared
  # data are there.
  set(broad33 ${MAGCONE_DATA_DIR}/broad/33_disturbed_attached_magnet_2cm.csv)
  if(EXISTS ${broad33})
    gui_render(recording_broad --recording ${broad33} --frames 20 --advance 60 --paused)
  else()
    message(STATUS "gui.render.recording_broad skipped: ${broad33} not found")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/malformed.json "{\"name\": \"broken\", \"duration_s\": ")
  set(shot ${CMAKE_CURRENT_BINARY_DIR}/screenshots/exit.png)
  gui_expect(unknown_option 2 "unknown option '--bogus'" --bogus)
  gui_expect(zero_frames 2 "--frames" --headless --frames 0 --screenshot ${shot})
  gui_expect(bad_size 2 "--size" --headless --frames 1 --size 10x10 --screenshot ${shot})
  gui_expect(unknown_preset 1 "unknown preset 'nope'" --headless --frames 1 --preset nope --screenshot ${shot})
  gui_expect(unknown_key 1 "unknown key" --headless --frames 1 --set filter.nosuch=1 --screenshot ${shot})
  gui_expect(out_of_range 1 "filter.r_uT" --headless --frames 1 --set filter.r_uT=-3 --screenshot ${shot})
  gui_expect(nan_value 1 "magnetometer.noise_uT" --headless --frames 1 --set magnetometer.noise_uT=nan --screenshot ${shot})
  gui_expect(missing_scenario 1 "cannot open" --headless --frames 1 --scenario /nonexistent/x.json --screenshot ${shot})
  gui_expect(malformed_scenario 1 "malformed.json.*malformed JSON" --headless --frames 1
             --scenario ${CMAKE_CURRENT_BINARY_DIR}/malformed.json --screenshot ${shot})
  gui_expect(unwritable_screenshot 3 "cannot write" --headless --frames 1 --screenshot /nonexistent/dir/x.png)
  gui_expect(no_display 4 "no display" --headless --frames 1 --screenshot ${shot})
  gui_expect(missing_recording 1 "nonexistent.csv" --headless --frames 1 --recording /nonexistent/nonexistent.csv --screenshot ${shot})
  gui_expect(bad_recording_format 1 "unknown recording format" --headless --frames 1
             --recording ${CMAKE_CURRENT_BINARY_DIR}/malformed.json --format tarot --screenshot ${shot})
  gui_expect(unknown_lesson 1 "unknown lesson 'nope'" --headless --frames 1 --lesson nope --screenshot ${shot})
  gui_expect(lesson_step_range 1 "has 3 steps" --headless --frames 1 --lesson rest-rank-3 --step 9 --screenshot ${shot})
  gui_expect(step_without_lesson 2 "--step needs --lesson" --headless --frames 1 --step 2 --screenshot ${shot})
  gui_expect(bad_lang 2 "--lang: expected en or uk" --headless --frames 1 --lang fr --screenshot ${shot})
  gui_expect(format_without_recording 2 "--format needs --recording" --headless --frames 1 --format broad --screenshot ${shot})
  # --option=VALUE like --option VALUE; decimal numbers only; a flag takes no value.
  gui_expect(equals_form 1 "unknown preset 'nope'" --headless --frames=1 --preset=nope --screenshot=${shot})
  gui_expect(equals_form_range 2 "--speed: expected a number in" --headless --frames 1 --speed=0x10 --screenshot ${shot})
  gui_expect(flag_with_value 2 "--headless takes no value" --headless=yes --frames 1 --screenshot ${shot})
  # A live device: the options' checks, a port that is not there.
  gui_expect(live_missing_port 1 "/nonexistent/tty: cannot open" --headless --serial /nonexistent/tty --summary ${shot}.json)
  gui_expect(live_not_a_terminal 1 "not a serial port or terminal" --headless --serial /dev/null --summary ${shot}.json)
  gui_expect(summary_without_serial 2 "need --serial" --headless --summary ${shot}.json)
  gui_expect(send_without_headless 2 "need --headless" --serial /dev/null --send-calibration)
  gui_expect(bad_baud 2 "--baud: expected a number" --headless --serial /dev/null --baud fast)
  # The live run end to end on pseudo-terminals (tests/live/test_live_pty.py): a simulated
  # board at 100 Hz in real time (three sessions at once, about 21 s, then 16 offline replays of other noise draws), the recording replayed
  # by magcone-cli, the calibration packet read back.
  if(TARGET magcone-cli)
    add_test(NAME live.run_pty
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/live/test_live_pty.py $<TARGET_FILE:magcone>
                     $<TARGET_FILE:magcone-cli> ${CMAKE_CURRENT_BINARY_DIR}/live-run)
    set_tests_properties(live.run_pty PROPERTIES LABELS app TIMEOUT 120)
    # Whether the hard iron's 3-sigma holds on that board (docs/soft-iron.md): the soft iron as
    # white noise ends over-confident, considered as one constant matrix it owns up to it.
    add_test(NAME live.board_trust
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/live/board_trust.py $<TARGET_FILE:magcone-cli>
                     30 7,1,2 --check)
    set_tests_properties(live.board_trust PROPERTIES LABELS app TIMEOUT 120)
  endif()
  # Xvfb servers are cheap but share the display numbers xvfb-run probes: one at a time.
  # Under the sanitizers (debug preset), Mesa's driver leaks a few bytes at exit from code
  # it dlcloses (unsymbolisable, not ours): leak checks stay on for the Lab and panel tests
  # above, which run the same app code without GL; ASan and UBSan errors still fail these.
  set_tests_properties(${gui_tests} PROPERTIES LABELS gui RESOURCE_LOCK xvfb TIMEOUT 120
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  if(NOT XVFB_RUN)
    set_tests_properties(${gui_tests} PROPERTIES DISABLED TRUE)
  endif()

  # Frame-time target (issue 3): 60 s of 100 Hz history in every plot, 1280x720, mean CPU
  # time of the app's thread per frame under 8 ms (Xvfb, llvmpipe), the fastest of three
  # runs. Release builds only; label bench (scripts/bench). The smoke run asserts no time.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME bench.frame_time_target
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/frame_time_check.sh ${app} 8.0 3)
    set_tests_properties(bench.frame_time_target PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 300
                         RESOURCE_LOCK xvfb)
  endif()
  add_test(NAME smoke.frame_time COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/frame_time_check.sh ${app} - 1)
  set_tests_properties(smoke.frame_time PROPERTIES LABELS smoke RESOURCE_LOCK xvfb TIMEOUT 120
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  if(NOT XVFB_RUN)
    set_tests_properties(smoke.frame_time PROPERTIES DISABLED TRUE)
  endif()
endif()
