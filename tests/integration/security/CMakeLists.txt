# DDS Security on loopback: secured runs, strangers, roles (docs/security.md).
# Domains 140-145 are this folder's.
add_executable(mg_test_intruder intruder.cc)
target_link_libraries(mg_test_intruder PRIVATE mg_wire)
target_include_directories(mg_test_intruder PRIVATE ${PROJECT_SOURCE_DIR})
mg_target_warnings(mg_test_intruder)
mg_library(mg_test_pki SOURCES pki.cc DEPS mg_test_support GTest::gtest)
mg_add_test(security_test SOURCES security_test.cc
            DEPS mg_test_pki mg_test_child mg_test_db_query nlohmann_json::nlohmann_json LABELS integration tsan TIMEOUT 300)
add_dependencies(security_test morphogrid mg_test_intruder)
