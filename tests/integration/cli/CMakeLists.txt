mg_add_test(cli_eval_test
  SOURCES cli_eval_test.cc
  DEPS mg_test_support nlohmann_json::nlohmann_json
  LABELS integration)
