# components/security: DDS Security keystores (OpenSSL) and the topic policy that becomes the
# governance and permissions documents (docs/SECURITY.md). No DDS: the DDS layer reads the
# files a keystore holds.
find_package(OpenSSL REQUIRED)

# The default policy is launch_configs/security_policy.yaml, compiled in.
set(policy_yaml ${CMAKE_SOURCE_DIR}/launch_configs/security_policy.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${policy_yaml})
file(READ ${policy_yaml} SAVIOUR_POLICY_YAML)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_policy.cc
     CONTENT "// Generated from launch_configs/security_policy.yaml. Do not edit.\nnamespace saviour::security {\nextern const char* const kBuiltInPolicyYaml;\nconst char* const kBuiltInPolicyYaml = R\"saviour_policy(@SAVIOUR_POLICY_YAML@)saviour_policy\";\n}\n"
     @ONLY)

saviour_library(saviour_security
  SRCS src/documents.cc src/keystore.cc src/policy.cc ${CMAKE_CURRENT_BINARY_DIR}/builtin_policy.cc
  DEPS yaml-cpp
  PUBLIC_DEPS saviour_dds_api OpenSSL::Crypto)

saviour_test(security_unit_test
  SRCS src/policy_test.cc src/keystore_test.cc
  DEPS saviour_security)

saviour_executable(saviour-keystore SRCS tools/keystore_main.cc DEPS saviour_security CLI11::CLI11)
