mg_add_test(cli_dds_config_test
  SOURCES dds_config_test.cc
  DEPS mg_cli mg_test_support CycloneDDS::ddsc
  LABELS unit)
