fivebar_library(pipeline SOURCES batch.cpp PUBLIC fivebar::report fivebar::io fivebar::sim fivebar::optimize Threads::Threads)
target_compile_definitions(fivebar_pipeline PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
