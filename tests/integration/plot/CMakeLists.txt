# `morphogrid plot` end to end: a miniature two-tier study run with
# `morphogrid run`, then SVG and PNG figures, bad inputs, read-only use.
mg_add_test(plot_cli_test SOURCES plot_cli_test.cc xml_check.cc ../cli/cli_test_util.cc
            LABELS integration TIMEOUT 120)
add_dependencies(plot_cli_test morphogrid)
