mg_add_test(cli_dds_config_test
  SOURCES dds_config_test.cc
  DEPS mg_cli mg_test_support CycloneDDS::ddsc
  LABELS unit)
mg_add_test(cli_report_test SOURCES report_test.cc DEPS mg_cli LABELS unit)
