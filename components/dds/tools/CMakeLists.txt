saviour_library(saviour_topic_tools SRCS topic_tools.cc INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS saviour_dds_registry)
saviour_executable(saviour SRCS saviour_main.cc DEPS saviour_topic_tools CLI11::CLI11)
