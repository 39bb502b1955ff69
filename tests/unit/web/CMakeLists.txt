mg_add_test(web_assets_test SOURCES assets_test.cc DEPS mg_web LABELS unit)
target_compile_definitions(web_assets_test PRIVATE "MG_THREE_JS=\"${MG_THREE_JS}\"")
