mg_add_test(cli_eval_test
  SOURCES cli_eval_test.cc cli_test_util.cc
  DEPS nlohmann_json::nlohmann_json
  LABELS integration)
