# coordinator/transport without DDS: what the status reader has heard
# (status_board.h), fed plain messages.
mg_add_test(transport_status_board_test SOURCES status_board_test.cc DEPS mg_coordinator LABELS unit)
