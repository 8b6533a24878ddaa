# Build-time code generator: IDL -> reflection (MessageTraits) and the type registry.
saviour_library(saviour_idl_model SRCS idl_model.cc INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
saviour_executable(saviour-idl-reflect SRCS idl_reflect_main.cc DEPS saviour_idl_model)
saviour_test(idl_model_test SRCS idl_model_test.cc DEPS saviour_idl_model)
