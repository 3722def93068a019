# The reference detector (the paper's pipeline) on Debian's OpenCV 4.6.
# Build: cmake -S detector_adapters/reference_cpp -B build/reference_cpp -DCMAKE_BUILD_TYPE=Release
#        cmake --build build/reference_cpp
cmake_minimum_required(VERSION 3.16)
project(wavebench_refdet CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio features2d video calib3d)

# Presets are embedded so the binary needs no data files at run time.
set(PRESET_DIR ${CMAKE_CURRENT_SOURCE_DIR}/presets)
file(GLOB PRESET_FILES CONFIGURE_DEPENDS ${PRESET_DIR}/*.cfg)
list(SORT PRESET_FILES)
set(EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/presets_embedded.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_CPP} -DPRESET_DIR=${PRESET_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  DEPENDS ${PRESET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  COMMENT "Embedding presets")

add_library(refdet_core STATIC
  src/params.cpp src/geometry.cpp src/dbscan.cpp src/hungarian.cpp src/periodicity.cpp
  src/feature_tracker.cpp src/ego_motion.cpp src/homography_fit.cpp src/motion_image.cpp src/sparse_motion.cpp src/salient_detector.cpp
  src/track_bank.cpp src/gesture_classifier.cpp src/pipeline.cpp src/output.cpp
  src/frame_source.cpp src/platform.cpp ${EMBEDDED_CPP})
target_include_directories(refdet_core PUBLIC src ${OpenCV_INCLUDE_DIRS})
target_link_libraries(refdet_core PUBLIC ${OpenCV_LIBS})
target_compile_options(refdet_core PUBLIC -Wall -Wextra)

add_executable(wavebench-refdet src/main.cpp)
target_link_libraries(wavebench-refdet PRIVATE refdet_core)

add_executable(wavebench-refdet-unit-tests tests/unit_tests.cpp)
target_link_libraries(wavebench-refdet-unit-tests PRIVATE refdet_core)

enable_testing()
add_test(NAME unit_tests COMMAND wavebench-refdet-unit-tests)
