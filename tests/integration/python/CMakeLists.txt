# docs/python.md run as the page gives it: its marked blocks against a live
# coordinator and worker on the loopback DDS configuration (domain id 163
# is this folder's) and their database, in the venv that
# deploy/local/tools.sh builds (skipped without it, unless
# MG_REQUIRE_PYTHON_DDS=1).
find_package(SQLite3 REQUIRED)
set(MG_PYTHON_VENV ${PROJECT_SOURCE_DIR}/build/python-venv CACHE PATH "The Python DDS venv of deploy/local/tools.sh")
mg_library(mg_test_python_recipe SOURCES recipe.cc DEPS mg_test_support)
mg_add_test(python_recipe_test SOURCES python_recipe_test.cc
            DEPS mg_test_python_recipe mg_test_child mg_test_pki nlohmann_json::nlohmann_json SQLite::SQLite3
            LABELS integration TIMEOUT 180)
target_compile_definitions(python_recipe_test PRIVATE MG_PYTHON_VENV="${MG_PYTHON_VENV}")
add_dependencies(python_recipe_test morphogrid)
