# Conversions between the plain runtime messages and the DDS samples
# (proto/idl/wire.h): round trips and the checks from_wire() makes.
mg_add_test(wire_promotion_test SOURCES promotion_wire_test.cc DEPS mg_wire LABELS unit)
mg_add_test(wire_worker_name_test SOURCES worker_name_wire_test.cc DEPS mg_wire LABELS unit)
mg_add_test(wire_coordinator_status_test SOURCES coordinator_status_wire_test.cc DEPS mg_wire LABELS unit)
mg_add_test(wire_result_fitness_test SOURCES result_fitness_wire_test.cc DEPS mg_wire LABELS unit)
mg_add_test(wire_batch_light_test SOURCES batch_light_wire_test.cc DEPS mg_wire LABELS unit)
mg_add_test(wire_text_test SOURCES text_wire_test.cc DEPS mg_wire LABELS unit)
