# `morphogrid report` end to end: a miniature vision study run with
# `morphogrid run --workers 0` (report_study.toml), `morphogrid assess`,
# assessments added through the Store, then the table, the JSON against mg_analysis, the
# page, determinism and bad input.
mg_add_test(report_cli_test SOURCES report_cli_test.cc
            DEPS mg_test_support mg_test_db_query mg_coordinator mg_analysis nlohmann_json::nlohmann_json
            LABELS integration TIMEOUT 120)
add_dependencies(report_cli_test morphogrid)
