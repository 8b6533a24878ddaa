# components/victim_detection: victims in camera images — skin colour and body parts (paper
# section 4). The library is pure (OpenCV, no DDS); node/ is the thin DDS side; tools/ renders
# training and evaluation scenes with the simulator's camera. All run as `saviour victims ...`.

# OpenCV's ml module (linear SVM training) is not in the shared saviour_opencv target.
find_library(OPENCV_ml_LIBRARY opencv_ml REQUIRED)
find_path(OPENCV_LBPCASCADES_DIR lbpcascade_profileface.xml
          PATHS /usr/share/opencv4/lbpcascades /usr/share/opencv/lbpcascades)

saviour_library(saviour_victim_detection
  SRCS
    src/body_parts.cc
    src/hog_detector.cc
    src/localisation.cc
    src/pose_history.cc
    src/skin_model.cc
    src/victim_detector.cc
    src/victim_tracker.cc
  PUBLIC_DEPS saviour_dds_api saviour_opencv ${OPENCV_ml_LIBRARY}
  DEPS fmt::fmt)

saviour_test(victim_detection_unit_test
  SRCS
    src/skin_model_test.cc
    src/hog_detector_test.cc
    src/body_parts_test.cc
    src/localisation_test.cc
    src/pose_history_test.cc
    src/victim_tracker_test.cc
    src/victim_detector_test.cc
  DEPS saviour_victim_detection)

# The DDS side and the tools: saviour-victims (run through `saviour victims ...`).
saviour_library(saviour_victim_detection_node
  SRCS node/conversion.cc node/victim_node.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS saviour_victim_detection saviour_dds CLI11::CLI11)
saviour_library(saviour_victim_detection_tools
  SRCS tools/scenes.cc tools/training.cc
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tools
  PUBLIC_DEPS saviour_victim_detection saviour_simulator)
saviour_executable(saviour-victims SRCS tools/victims_main.cc
  DEPS saviour_victim_detection_node saviour_victim_detection_tools saviour_simulator_node
       CLI11::CLI11)
foreach(target saviour_victim_detection_node saviour-victims)
  target_compile_definitions(${target} PRIVATE SAVIOUR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             SAVIOUR_HAARCASCADES_DIR="${OPENCV_HAARCASCADES_DIR}")
endforeach()

saviour_test(victim_detection_node_test
  SRCS node/conversion_test.cc node/victim_node_test.cc tools/scenes_test.cc
  DEPS saviour_victim_detection_node saviour_victim_detection_tools saviour_simulator_node
  TIMEOUT 120)
if(TARGET victim_detection_node_test)
  target_compile_definitions(victim_detection_node_test PRIVATE
                             SAVIOUR_HAARCASCADES_DIR="${OPENCV_HAARCASCADES_DIR}")
endif()
if(TARGET victim_detection_unit_test)
  target_compile_definitions(victim_detection_unit_test PRIVATE
                             SAVIOUR_HAARCASCADES_DIR="${OPENCV_HAARCASCADES_DIR}"
                             SAVIOUR_LBPCASCADES_DIR="${OPENCV_LBPCASCADES_DIR}")
endif()
