# Programs that embed the library the way a user would; each runs as a test.
add_executable(example_embed embed.cpp)
target_link_libraries(example_embed PRIVATE deconflict::deconflict)
add_test(NAME example_embed COMMAND example_embed)
