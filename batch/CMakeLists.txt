add_library(fivebar_batch batch.cpp)
target_link_libraries(fivebar_batch PUBLIC fivebar_io fivebar_sim fivebar_problems Threads::Threads)
target_compile_definitions(fivebar_batch PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
