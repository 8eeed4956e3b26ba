# Small scenes end to end. The hydrogel compression takes half a minute in Release and far longer
# under AddressSanitizer, so every test here is also labelled slow, which the sanitizer run of
# tools/test leaves out.
set_property(DIRECTORY PROPERTY LABELS slow)
mcdem_add_test_suite(cases_tests hydrogel_compression_test.cpp)
target_link_libraries(cases_tests PRIVATE mcdem::io)
target_compile_definitions(cases_tests PRIVATE MCDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
