# proto unit tests (the unroll/ subfolder registers its own).
mg_add_test(allocator_test SOURCES allocator_test.cc DEPS mg_proto ${CMAKE_DL_LIBS} LABELS unit)
mg_add_test(proto_rng_test SOURCES rng_test.cc DEPS mg_proto LABELS unit)
mg_add_test(proto_digest_test SOURCES digest_test.cc DEPS mg_proto LABELS unit)
mg_add_test(proto_utf8_test SOURCES utf8_test.cc DEPS mg_proto LABELS unit)
mg_add_test(genome_validate_test SOURCES genome_validate_test.cc DEPS mg_proto LABELS unit)
mg_add_test(genome_codec_test SOURCES genome_json_test.cc genome_binary_test.cc
            genome_robustness_test.cc DEPS mg_proto LABELS unit)
mg_add_test(random_genome_test SOURCES random_genome_test.cc DEPS mg_proto LABELS unit)
mg_add_test(proto_security_identity_test SOURCES security_identity_test.cc DEPS mg_proto mg_test_support LABELS unit)
